// Coarser levels of the lh / fs modes' dense volumes (gpu/aux_volumes.h), for the GPU memory
// budget (issue 7): when the aux texture does not fit the room the budget leaves it, the GL
// raycaster stores it 2x coarser per axis, as many times as needed (dims ceil(d / 2) per level,
// as sparse/lod_level.h), and samples it at the matching coordinate. No GL here.
//
// - The LH pair: each coarse voxel is the mean of each component over the (up to 2 x 2 x 2) finer
//   voxels it covers. Why the mean and not one of the eight: the shader samples the pair
//   trilinearly, and the trilinear sample of the finer level at a coarse voxel's centre (which
//   lies midway between the eight) is exactly their mean, so level 1 is what the finer texture
//   shows there; picking one voxel would alias thin boundaries away (or in). Near one boundary
//   the eight pairs are nearly the same (L, H), so the mean keeps the pair; where two boundaries
//   meet it blends them, as the trilinear lookup of the full texture does between them.
//   Sampled at scan position p: coarse texel coordinate (p + 0.5) / 2^L (shaders/classify_2d_lh).
// - The size bins: each coarse voxel is the largest pore bin (1..254) among the voxels it covers,
//   so a pore is never lost (it grows by up to 2^L - 1 voxels); without a pore voxel: 255 (too
//   big) if one occurs, else 0. Sampled at the scan voxel v nearest p: coarse voxel v >> L.
// - The LH pair in RG16 (GL_RG16, normalized): q = round(clamp((v - vmin) / (vmax - vmin), 0, 1)
//   * 65535), the value the shader's LUT lookup takes (it clamps to [0, 1] too). The error is at
//   most 0.5 / 65535 of the scan's range per value (7.6e-6 of the LUT axis, 1/500 of one of its
//   256 bins; a trilinear blend of quantized values stays within the same bound), half the bytes.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "gpu/aux_volumes.h"
#include "gpu/block_culling_lh_fs.h"

namespace ctvdb::gpu {

LhPairVolume downsampleLhPair(const LhPairVolume& finer);
SizeBinVolume downsampleSizeBins(const SizeBinVolume& finer);

// The pair quantized to 16 bits over [vmin, vmax] (2 per voxel, interleaved like values).
std::vector<std::uint16_t> quantizeLhPair(const LhPairVolume& lh, double vmin, double vmax);
// The largest quantization error of quantizeLhPair in values as read: (vmax - vmin) / 131070.
double lhQuantizationError(double vmin, double vmax);

// Per leaf of the scan (scanDims; LeafStats order): the ranges of what a sample in the leaf reads
// from level `level` of the volume (coarse: that level). Level 0 gives lhLeafRanges /
// sizeBinLeafRanges. The culling (gpu/block_culling_lh_fs.h) dilates these over the 26
// neighbours as it does the full-resolution ranges.
LhLeafRanges lhLeafRangesAtLevel(const LhPairVolume& coarse, int level, const std::array<std::int64_t, 3>& scanDims);
SizeBinLeafRanges sizeBinLeafRangesAtLevel(const SizeBinVolume& coarse, int level,
                                           const std::array<std::int64_t, 3>& scanDims);

}  // namespace ctvdb::gpu
