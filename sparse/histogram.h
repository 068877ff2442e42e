// The 1D density histogram and the 2D density x gradient-magnitude histogram, straight from the
// tree (no gradient volume), in uint64 counts. The definition, so any tool can check it:
//   d_bin = min(255, floor((v - vmin) * 256 / (vmax - vmin)))   (all in bin 0 if vmax == vmin)
//   g     = central differences in world units, indices clamped to the border voxel
//   g_bin = min(255, floor(g * 256 / gmax))                     (all in bin 0 if gmax == 0)
// vmin, vmax and gmax are the scan's own. Tiles and background count with their voxel counts.
#pragma once
#include <cstdint>
#include <vector>

#include "io/progress.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct Histograms {
  static constexpr int kBins = 256;
  double valueMin = 0.0, valueMax = 0.0;  // as read
  double gradientMax = 0.0;
  std::vector<std::uint64_t> density;          // kBins, density bin 0 first
  std::vector<std::uint64_t> densityGradient;  // kBins * kBins, index g_bin * kBins + d_bin

  std::uint64_t at(int densityBin, int gradientBin) const {
    return densityGradient[static_cast<std::size_t>(gradientBin) * kBins + densityBin];
  }
  bool operator==(const Histograms& o) const {
    return valueMin == o.valueMin && valueMax == o.valueMax && gradientMax == o.gradientMax && density == o.density &&
           densityGradient == o.densityGradient;
  }
};

// d_bin of a value as read.
int densityBin(double value, double vmin, double vmax);
// g_bin of a gradient magnitude.
int gradientBin(double g, double gmax);

// gradientMax is the scan's largest gradient magnitude (LeafStats::gradientMax).
Histograms computeHistograms(const Volume& volume, double gradientMax, io::Interrupter* progress = nullptr);
// The same, bit for bit, one chunk window (with one layer of halo) at a time.
Histograms computeHistograms(ScanChunks& chunks, const ChunkPlan& plan, double gradientMax,
                             io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
