#include "sparse/histogram.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "sparse/block_gradient.h"
#include "sparse/density_bins.h"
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

template <typename GridT>
Histograms histogramsTyped(const GridT& grid, const Volume& volume, double gmax, io::Interrupter* progress) {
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

  tbb::enumerable_thread_specific<std::vector<std::uint64_t>> local(
      [] { return std::vector<std::uint64_t>(static_cast<std::size_t>(kBins) * kBins, 0); });
  const std::int64_t n = table.size();
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};
  if (progress) progress->start("Histograms");
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 64), [&](const auto& r) {
    auto& h = local.local();
    PaddedBlock<W> p;
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      const auto b = table.coordsZFastest(i);
      visitBlockGradients(
          table, b[0], b[1], b[2], scale, p,
          [&](ValueT value, std::int64_t count) { h[dbin(value)] += static_cast<std::uint64_t>(count); },
          [&](W value, double g) {
            g *= gradientScale;
            // g * 256 / gmax, evaluated in that order, as the definition reads.
            int gb = 0;
            if (!flatGradients) gb = static_cast<int>(std::min(255.0, std::floor(g * 256.0 / gmax)));
            h[static_cast<std::size_t>(gb) * kBins + dbin(value)]++;
          });
    }
    const std::int64_t d = done.fetch_add(r.size()) + r.size();
    if (progress && progress->wasInterrupted(io::percentOf(d, n))) cancelled = true;
  });
  if (progress) progress->end();
  if (cancelled) throw io::Cancelled();

  Histograms out;
  out.valueMin = info.minValue;
  out.valueMax = info.maxValue;
  out.gradientMax = gmax;
  out.densityGradient.assign(static_cast<std::size_t>(kBins) * kBins, 0);
  // Integer sums: the order of the merge cannot change the result.
  for (const auto& h : local)
    for (std::size_t k = 0; k < h.size(); ++k) out.densityGradient[k] += h[k];
  out.density.assign(kBins, 0);
  for (int g = 0; g < kBins; ++g)
    for (int d = 0; d < kBins; ++d) out.density[d] += out.densityGradient[static_cast<std::size_t>(g) * kBins + d];
  return out;
}

}  // namespace

Histograms computeHistograms(const Volume& volume, double gradientMax, io::Interrupter* progress) {
  return visitGrid(volume, [&](const auto& grid) { return histogramsTyped(grid, volume, gradientMax, progress); });
}

}  // namespace ctvdb::sparse
