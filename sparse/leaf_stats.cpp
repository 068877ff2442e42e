#include "sparse/leaf_stats.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>

#include "sparse/block_gradient.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

template <typename GridT>
LeafStats statsTyped(const GridT& grid, const Volume& volume, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  using W = GatherType<typename TreeT::ValueType>;
  const BlockTable<TreeT> table(grid.tree(), volume.scan().dims);
  const GradientScale scale(volume.scan().spacing);
  const VolumeInfo& info = volume.info();

  LeafStats stats;
  stats.blocks = table.blocks();
  const std::int64_t n = table.size();
  stats.minValue.assign(n, 0.f);
  stats.maxValue.assign(n, 0.f);
  stats.maxGradient.assign(n, 0.f);
  std::vector<double> blockGradientMax(n, 0.0);

  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};
  if (progress) progress->start("Leaf statistics");
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 64), [&](const auto& r) {
    PaddedBlock<W> p;
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      const auto b = table.coordsZFastest(i);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo, g = 0.0;
      visitBlockGradients(
          table, b[0], b[1], b[2], scale, p,
          [&](auto value, std::int64_t) { lo = hi = static_cast<double>(value); },
          [&](W value, double gm) {
            const double v = static_cast<double>(value);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            g = std::max(g, gm);
          });
      const std::int64_t k = table.index(b[0], b[1], b[2]);
      stats.minValue[k] = static_cast<float>(info.toValue(lo));
      stats.maxValue[k] = static_cast<float>(info.toValue(hi));
      stats.maxGradient[k] = static_cast<float>(g * info.scale);
      blockGradientMax[k] = g * info.scale;
    }
    const std::int64_t d = done.fetch_add(r.size()) + r.size();
    if (progress && progress->wasInterrupted(io::percentOf(d, n))) cancelled = true;
  });
  if (progress) progress->end();
  if (cancelled) throw io::Cancelled();
  for (double g : blockGradientMax) stats.gradientMax = std::max(stats.gradientMax, g);
  return stats;
}

}  // namespace

LeafStats computeLeafStats(const Volume& volume, io::Interrupter* progress) {
  return visitGrid(volume, [&](const auto& grid) { return statsTyped(grid, volume, progress); });
}

}  // namespace ctvdb::sparse
