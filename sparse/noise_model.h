// The scan's noise, measured from its own voxels in homogeneous material: its standard deviation
// (for the whole scan and locally, on tiles of 4^3 blocks) and its autocorrelation along each
// axis. Reconstructed CT noise is correlated (the detector's blur, the reconstruction filter,
// streaks and rings), so k neighbouring voxels are not k independent samples: the correlation
// volume V_c = prod_a (1 + 2 sum_{l=1..3} rho_a(l)) is how many voxels one independent sample
// spans, and a pore of n voxels holds max(1, n / V_c) of them.
//
// Blocks measured: 8^3 blocks of the main material and their face neighbours (every voxel between
// the air-material ISO-10 level and the threshold to the next material, from the leaf statistics;
// in thin parts with fewer than 32 such blocks, the block alone), sampled on a regular lattice of
// blocks so that at most ~65 000 are read. In each, the residual after the block's mean and linear
// trend (cupping, beam hardening) gives the variance and the lag products; blocks whose robust
// spread (1.4826 MAD) is more than 1.5x from the median block's hold structure, not noise, and are
// left out. Where noise crosses the ISO-10 level so often that the test of every voxel would keep
// only the quieter blocks (the lower bound within 3.5 histogram sigma of the material), every
// lattice block that may be material is read instead, and those whose mean lies within 10 % of
// the air-material gap of the material's level and whose trend is flat (within 15 %) are kept:
// for Gaussian noise the mean and the trend are independent of the residual, so that choice does
// not bias the noise either.
// Deterministic: per-block sums, merged in block order. No OpenVDB in this header.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "io/progress.h"
#include "sparse/leaf_stats.h"
#include "sparse/material_levels.h"
#include "sparse/scan_chunks.h"

namespace ctvdb::sparse {

constexpr int kNoiseMaxLag = 3;
constexpr int kNoiseTileBlocks = 4;  // a tile of the local noise map is 4^3 blocks (32^3 voxels)

struct NoiseModel {
  double sigma = 0.0;  // pooled standard deviation (values as read); 0 when nothing was measured
  double level = 0.0;  // the measured blocks' mean value: the main material's level, unbiased by blur
  // [axis][lag], lag 0 is 1.
  std::array<std::array<double, kNoiseMaxLag + 1>, 3> autocorrelation{};
  double correlationVolume = 1.0;  // voxels per independent sample, >= 1
  std::int64_t measuredBlocks = 0;
  // How the blocks were chosen: false, by their voxels (all between the air-material ISO-10 level
  // and the next material); true, where noise crosses those levels so often that the voxel test
  // would pick the quieter blocks, by their means and trends once read.
  bool blocksByMean = false;
  std::int64_t blockStride = 1;    // the sampling lattice, in blocks along each axis
  std::array<std::int64_t, 3> tiles{0, 0, 0};
  std::vector<float> tileSigma;  // per tile, 0 where no block was measured

  // The local sigma at an index-space point: the pooled sigma of the tiles within one tile of it
  // that hold measurements, else the scan's sigma (else `fallback`).
  double sigmaAt(const std::array<double, 3>& index, double fallback) const;
  double independentSamples(double voxels) const {
    return voxels / correlationVolume > 1.0 ? voxels / correlationVolume : 1.0;
  }
};

NoiseModel measureNoise(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                        const MaterialLevels& levels, io::Interrupter* progress = nullptr);
NoiseModel measureNoise(const Volume& volume, const LeafStats& stats, const MaterialLevels& levels,
                        io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
