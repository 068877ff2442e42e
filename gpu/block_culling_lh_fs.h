// Block culling for the LH and feature-size modes (thesis §3.4.2, §3.5.2, culled as §3.3.1 does):
// per 8^3 leaf, the ranges of what those modes classify by, against summed-area tables of the
// lookup tables' opacity. Four lookups a leaf, integer counts, so the answer is exact. No GL here.
//
// - lh: the min/max of the first and of the second LH value over each leaf, dilated over its 26
//   neighbours (a trilinear sample near a face blends the neighbour's voxels), give a rectangle of
//   (first bin, second bin), widened by one bin on each side for the entries a bilinear lookup
//   blends in (gpu/block_culling_2d.h); the leaf is active when the 2D table has a visible entry
//   there. GM modulation can only lower the opacity, so it is not needed for the answer.
// - fs: the pore samples take the 2D table at (density, size bin), the rest the 1D table. Per leaf,
//   over the leaf and its 26 neighbours (the nearest voxel of a sample in a leaf can lie in the
//   next one): the density range (LeafStats), the range of the size bins 1..254 that occur, and
//   whether any untagged (0) or too-big (255) voxel occurs. Active when the density bins (+-1) x
//   the size-bin rows hold a visible 2D entry, or an untagged / too-big voxel occurs and the 1D
//   table's summed-area table has a visible entry over the density range.
#pragma once
#include <cstdint>
#include <vector>

#include "gpu/aux_volumes.h"
#include "gpu/block_culling.h"
#include "gpu/block_culling_2d.h"
#include "sparse/leaf_stats.h"

namespace ctvdb::gpu {

// Per leaf (LeafStats order, over the leaf's own voxels): the LH pair's ranges, values as read.
struct LhLeafRanges {
  std::array<std::int64_t, 3> leaves{0, 0, 0};
  std::vector<float> firstMin, firstMax, secondMin, secondMax;
  // Empty ranges (min > max) over `grid` leaves per axis; add() widens a leaf's ranges by one voxel's pair.
  explicit LhLeafRanges(const std::array<std::int64_t, 3>& grid = {0, 0, 0});
  void add(std::int64_t leaf, float first, float second);
};
LhLeafRanges lhLeafRanges(const LhPairVolume& lh);

// Per leaf: the smallest and largest size bin in 1..254 (min > max: no pore voxel), and whether an
// untagged or too-big voxel (bin 0 or 255) occurs.
struct SizeBinLeafRanges {
  std::array<std::int64_t, 3> leaves{0, 0, 0};
  std::vector<float> binMin, binMax;
  std::vector<float> other;  // 1: the leaf holds a voxel of bin 0 or 255
  explicit SizeBinLeafRanges(const std::array<std::int64_t, 3>& grid = {0, 0, 0});
  void add(std::int64_t leaf, int bin);
};
SizeBinLeafRanges sizeBinLeafRanges(const SizeBinVolume& bins);

// sat: of the 2D LUT's alpha (x: first, y: second). vmin/vmax: the scan's value range.
std::vector<std::uint8_t> activeBlocksLh(const sparse::LeafStats& stats, const LhLeafRanges& ranges,
                                         const OpacitySat2D& sat, double vmin, double vmax);
// sat2d: of the 2D LUT's alpha (x: density, y: size bin); sat1d: of the 1D LUT's alpha.
std::vector<std::uint8_t> activeBlocksFs(const sparse::LeafStats& stats, const SizeBinLeafRanges& ranges,
                                         const OpacitySat2D& sat2d, const OpacitySat1D& sat1d, double vmin,
                                         double vmax);

}  // namespace ctvdb::gpu
