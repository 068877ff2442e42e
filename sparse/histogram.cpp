#include "sparse/histogram.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>

#include "io/sub_progress.h"
#include "sparse/block_gradient.h"
#include "sparse/density_bins.h"
#include "sparse/parallel_cancel.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

// NaN bins to 0: clamp passes NaN through and converting it to int is undefined.
int densityBin(double value, double vmin, double vmax) {
  if (!(vmax > vmin)) return 0;
  const double b = std::floor((value - vmin) * 256.0 / (vmax - vmin));
  return b >= 0.0 ? static_cast<int>(std::min(b, 255.0)) : 0;
}

int gradientBin(double g, double gmax) {
  if (!(gmax > 0.0)) return 0;
  const double b = std::floor(g * 256.0 / gmax);
  return b >= 0.0 ? static_cast<int>(std::min(b, 255.0)) : 0;
}

namespace {

// Adds the blocks of layers [bz0, bz1) to counts (kBins * kBins, g_bin * kBins + d_bin); `volume`
// holds those layers and one layer of halo on each side.
template <typename GridT>
void histogramsTyped(const GridT& grid, const Volume& volume, std::int64_t bz0, std::int64_t bz1, double gmax,
                     std::vector<std::uint64_t>& counts, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  using ValueT = typename TreeT::ValueType;
  using W = GatherType<ValueT>;
  constexpr int kBins = Histograms::kBins;
  const BlockTable<TreeT> table(grid.tree(), volume.scan().dims);
  const GradientScale scale(volume.scan().spacing);
  const VolumeInfo& info = volume.info();
  const DensityBins<ValueT> dbin(info);
  const double gradientScale = info.scale;  // stored units to values as read
  const bool flatGradients = !(gmax > 0.0);
  const auto& nb = table.blocks();
  const auto& dims = table.dims();
  const std::int64_t layers = bz1 - bz0;

  tbb::enumerable_thread_specific<std::vector<std::uint64_t>> local(
      [] { return std::vector<std::uint64_t>(static_cast<std::size_t>(kBins) * kBins, 0); });
  const std::int64_t n = nb[0] * nb[1] * layers;
  cancellableFor<std::int64_t>(0, n, 64, progress, [&](const auto& r) {
    auto& h = local.local();
    PaddedBlock<W> p;
    W values[512];
    double g[512];
    std::uint8_t gbin[512];
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      // Z fastest inside the layers, as BlockTable::coordsZFastest.
      const std::array<std::int64_t, 3> b = {i / (layers * nb[1]), (i / layers) % nb[1], bz0 + i % layers};
      if (isFlatBlock(table, b[0], b[1], b[2])) {
        const std::int64_t count = std::min<std::int64_t>(8, dims[0] - b[0] * 8) *
                                   std::min<std::int64_t>(8, dims[1] - b[1] * 8) *
                                   std::min<std::int64_t>(8, dims[2] - b[2] * 8);
        h[dbin(table.at(b[0], b[1], b[2]).value)] += static_cast<std::uint64_t>(count);
        continue;
      }
      gatherPadded(table, b[0], b[1], b[2], p);
      const int inScan = blockGradientMagnitudes(p, scale, values, g);
      // g * 256 / gmax, evaluated in that order, as the definition reads (g >= 0, so the
      // truncation is the floor; NaN bins to 255 as std::min(255.0, NaN) did).
      if (flatGradients) std::fill(gbin, gbin + inScan, std::uint8_t{0});
      else
        for (int k = 0; k < inScan; ++k) {
          const double t = g[k] * gradientScale * 256.0 / gmax;
          gbin[k] = static_cast<std::uint8_t>(t < 255.0 ? static_cast<int>(t) : 255);
        }
      for (int k = 0; k < inScan; ++k) h[static_cast<std::size_t>(gbin[k]) * kBins + dbin(values[k])]++;
    }
  });
  // Integer sums: the order of the merge cannot change the result.
  for (const auto& h : local)
    for (std::size_t k = 0; k < h.size(); ++k) counts[k] += h[k];
}

}  // namespace

Histograms computeHistograms(const Volume& volume, double gradientMax, io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return computeHistograms(*chunks, wholeScanPlan(volume.info()), gradientMax, progress);
}

Histograms computeHistograms(ScanChunks& chunks, const ChunkPlan& plan, double gradientMax, io::Interrupter* progress) {
  constexpr int kBins = Histograms::kBins;
  const VolumeInfo& info = chunks.header().info();
  Histograms out;
  out.valueMin = info.minValue;
  out.valueMax = info.maxValue;
  out.gradientMax = gradientMax;
  out.densityGradient.assign(static_cast<std::size_t>(kBins) * kBins, 0);
  if (progress) progress->start("Histograms");
  // One layer of halo: the gradient's one-voxel apron.
  forEachChunkWindow(chunks, plan, 1, progress, [&](const auto& chunk, const Volume& window, io::Interrupter* sub) {
    visitGrid(window, [&](const auto& grid) {
      histogramsTyped(grid, window, chunk[0], chunk[1], gradientMax, out.densityGradient, sub);
    });
  });
  if (progress) progress->end();
  out.density.assign(kBins, 0);
  for (int g = 0; g < kBins; ++g)
    for (int d = 0; d < kBins; ++d) out.density[d] += out.densityGradient[static_cast<std::size_t>(g) * kBins + d];
  return out;
}

}  // namespace ctvdb::sparse
