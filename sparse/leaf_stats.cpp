#include "sparse/leaf_stats.h"

#include <algorithm>
#include <limits>

#include "io/sub_progress.h"
#include "sparse/block_gradient.h"
#include "sparse/parallel_cancel.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

// Fills the blocks of layers [bz0, bz1) of `stats` (sized for the whole scan) from `volume`,
// which holds those layers and one layer of halo on each side.
template <typename GridT>
void statsTyped(const GridT& grid, const Volume& volume, std::int64_t bz0, std::int64_t bz1, LeafStats& stats,
                std::vector<double>& blockGradientMax, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  using W = GatherType<typename TreeT::ValueType>;
  const BlockTable<TreeT> table(grid.tree(), volume.scan().dims);
  const GradientScale scale(volume.scan().spacing);
  const VolumeInfo& info = volume.info();
  const auto& nb = table.blocks();
  const std::int64_t layers = bz1 - bz0;
  const std::int64_t n = nb[0] * nb[1] * layers;

  cancellableFor<std::int64_t>(0, n, 64, progress, [&](const auto& r) {
    PaddedBlock<W> p;
    W values[512];
    double gm[512];
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      // Z fastest inside the layers, as BlockTable::coordsZFastest.
      const std::array<std::int64_t, 3> b = {i / (layers * nb[1]), (i / layers) % nb[1], bz0 + i % layers};
      double lo = std::numeric_limits<double>::infinity(), hi = -lo, g = 0.0;
      if (isFlatBlock(table, b[0], b[1], b[2])) {
        lo = hi = static_cast<double>(table.at(b[0], b[1], b[2]).value);
      } else {
        gatherPadded(table, b[0], b[1], b[2], p);
        const int inScan = blockGradientMagnitudes(p, scale, values, gm);
        for (int k = 0; k < inScan; ++k) {
          const double v = static_cast<double>(values[k]);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          g = std::max(g, gm[k]);
        }
      }
      const std::int64_t k = table.index(b[0], b[1], b[2]);
      stats.minValue[k] = static_cast<float>(info.toValue(lo));
      stats.maxValue[k] = static_cast<float>(info.toValue(hi));
      stats.maxGradient[k] = static_cast<float>(g * info.scale);
      blockGradientMax[k] = g * info.scale;
    }
  });
}

// Layers [bz0, bz1) of streamed statistics into the scan's.
void copyLayers(const LayerStats& from, std::int64_t bz0, std::int64_t bz1, LeafStats& to) {
  const std::int64_t perLayer = to.blocks[0] * to.blocks[1];
  const std::size_t src = static_cast<std::size_t>((bz0 - from.firstLayer) * perLayer);
  const std::size_t dst = static_cast<std::size_t>(bz0 * perLayer), n = static_cast<std::size_t>((bz1 - bz0) * perLayer);
  std::copy_n(from.minValue.begin() + src, n, to.minValue.begin() + dst);
  std::copy_n(from.maxValue.begin() + src, n, to.maxValue.begin() + dst);
  std::copy_n(from.maxGradient.begin() + src, n, to.maxGradient.begin() + dst);
}

}  // namespace

LeafStats computeLeafStats(const Volume& volume, io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return computeLeafStats(*chunks, wholeScanPlan(volume.info()), progress);
}

LeafStats computeLeafStats(ScanChunks& chunks, const ChunkPlan& plan, io::Interrupter* progress) {
  const VolumeInfo& info = chunks.header().info();
  LeafStats stats;
  for (int a = 0; a < 3; ++a) stats.blocks[a] = (info.scan.dims[a] + 7) / 8;
  const std::int64_t n = stats.size();
  stats.minValue.assign(n, 0.f);
  stats.maxValue.assign(n, 0.f);
  stats.maxGradient.assign(n, 0.f);
  std::vector<double> blockGradientMax(n, 0.0);
  if (progress) progress->start("Leaf statistics");
  // One layer of halo: the gradient's one-voxel apron.
  double streamedMax = 0.0;
  forEachChunkWindow(chunks, plan, 1, progress, [&](const auto& chunk, const Volume& window, io::Interrupter* sub) {
    // Statistics streamed while the window was ingested are the same, bit for bit.
    if (const auto& s = window.impl().streamedStats; s && s->covers(chunk[0], chunk[1])) {
      copyLayers(*s, chunk[0], chunk[1], stats);
      streamedMax = std::max(streamedMax, s->gradientMax);
      return;
    }
    visitGrid(window, [&](const auto& grid) {
      statsTyped(grid, window, chunk[0], chunk[1], stats, blockGradientMax, sub);
    });
  });
  if (progress) progress->end();
  // The maximum of the blocks' maxima: the same whatever the chunks.
  stats.gradientMax = streamedMax;
  for (double g : blockGradientMax) stats.gradientMax = std::max(stats.gradientMax, g);
  return stats;
}

}  // namespace ctvdb::sparse
