#include "sparse/lh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "sparse/block_table.h"
#include "sparse/float_grid_copy.h"
#include "sparse/leaf_layout.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh_grid.h"
#include "sparse/lh_lanes_avx2.h"
#include "sparse/lh_typed.h"
#include "sparse/vdb_write.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

LhVolume::LhVolume() : impl_(std::make_shared<Impl>()) {}
LhVolume::LhVolume(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
LhVolume::~LhVolume() = default;
LhVolume::LhVolume(const LhVolume&) = default;
LhVolume& LhVolume::operator=(const LhVolume&) = default;

const std::vector<std::uint64_t>& LhVolume::histogram() const { return impl_->histogram; }
double LhVolume::threshold() const { return impl_->threshold; }
double LhVolume::stepSize() const { return impl_->stepSize; }
int LhVolume::maxSteps() const { return impl_->maxSteps; }
std::int64_t LhVolume::tracedVoxels() const { return impl_->traced; }
std::int64_t LhVolume::limitedTraces() const { return impl_->limited; }

double LhVolume::first(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const openvdb::Coord c(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
  return visitLhGrids(*this, [&](const auto& f, const auto&) { return static_cast<double>(f.tree().getValue(c)); }) *
             impl_->scale -
         impl_->offset * impl_->scale;
}

double LhVolume::second(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const openvdb::Coord c(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
  return visitLhGrids(*this, [&](const auto&, const auto& s) { return static_cast<double>(s.tree().getValue(c)); }) *
             impl_->scale -
         impl_->offset * impl_->scale;
}

bool lhVectorLanesAvailable() { return lh_detail::lhLanesAvx2(); }

double deriveHomogeneityThreshold(const Volume& /*volume*/, const Histograms& h) {
  const double gmax = h.gradientMax;
  if (!(gmax > 0.0) || h.densityGradient.empty()) return 0.0;
  constexpr int kBins = Histograms::kBins;
  std::uint64_t perBin[kBins] = {};
  std::uint64_t total = 0;
  for (int g = 0; g < kBins; ++g) {
    for (int d = 0; d < kBins; ++d) perBin[g] += h.at(d, g);
    total += perBin[g];
  }
  double median = 0.0;
  const double half = 0.5 * static_cast<double>(total);
  double below = 0.0;
  for (int g = 0; g < kBins; ++g) {
    const double n = static_cast<double>(perBin[g]);
    if (n > 0 && below + n >= half) {
      median = (g + (half - below) / n) * gmax / kBins;
      break;
    }
    below += n;
  }
  return std::max(3.0 * median, gmax / 64.0);
}


namespace {

void checkLhOptions(const LhOptions& options) {
  if (!(options.stepSize > 0.0) || !std::isfinite(options.stepSize))
    throw std::invalid_argument("LH step size must be positive");
  if (options.maxSteps < 1) throw std::invalid_argument("LH max steps must be at least 1");
}

}  // namespace

std::int64_t lhHaloLayers(const LhOptions& options) {
  // The trace's reach, plus the trilinear sample's and its gradient's neighbourhood (2 voxels).
  const double reach = options.maxSteps * options.stepSize + 2.0;
  return static_cast<std::int64_t>(std::ceil(reach / kLeafDim));
}

LhVolume computeLh(const Volume& volume, const LhOptions& options, io::Interrupter* progress,
                   const Histograms* histograms) {
  checkLhOptions(options);
  double threshold = options.homogeneityThreshold;
  if (!(threshold >= 0.0)) {
    if (histograms) {
      threshold = deriveHomogeneityThreshold(volume, *histograms);
    } else {
      const LeafStats stats = computeLeafStats(volume, progress);
      const Histograms h = computeHistograms(volume, stats.gradientMax, progress);
      threshold = deriveHomogeneityThreshold(volume, h);
    }
  }
  const std::int64_t layers = (volume.scan().dims[2] + 7) / 8;
  if (progress) progress->start("LH values");
  LhVolume out(visitGrid(volume, [&](const auto& grid) {
    return lhTyped(grid, volume, 0, layers, threshold, options, progress);
  }));
  if (progress) progress->end();
  return out;
}

LhVolume computeLh(ScanChunks& chunks, const ChunkPlan& plan, const LhOptions& options, const Histograms& histograms,
                   io::Interrupter* progress, const LhChunkFn& onChunk) {
  checkLhOptions(options);
  const Volume& header = chunks.header();
  const double threshold =
      options.homogeneityThreshold >= 0.0 ? options.homogeneityThreshold : deriveHomogeneityThreshold(header, histograms);
  std::shared_ptr<LhVolume::Impl> total;
  const bool keepGrids = plan.whole();  // the grids of more than one chunk are not kept
  if (progress) progress->start("LH values");
  forEachChunkWindow(chunks, plan, lhHaloLayers(options), progress, [&](const auto& chunk, const Volume& window, io::Interrupter* sub) {
    auto part = visitGrid(window, [&](const auto& grid) {
      return lhTyped(grid, window, chunk[0], chunk[1], threshold, options, sub);
    });
    if (onChunk) onChunk(LhVolume(part), chunk[0] * kLeafDim, std::min(chunk[1] * kLeafDim, header.scan().dims[2]));
    if (!total) {
      total = part;
      if (!keepGrids) {
        total->first = total->first->copyGridWithNewTree();
        total->second = total->second->copyGridWithNewTree();
      }
      return;
    }
    // Integer sums: the same whatever the chunks.
    for (std::size_t k = 0; k < total->histogram.size(); ++k) total->histogram[k] += part->histogram[k];
    total->traced += part->traced;
    total->limited += part->limited;
  });
  if (progress) progress->end();
  return LhVolume(total);
}

namespace {

template <typename GridT>
LhError errorTyped(const GridT& density, const GridT& tf, const GridT& ts, const GridT& rf, const GridT& rs,
                   const Volume& volume) {
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;
  const auto& dims = volume.scan().dims;
  const BlockTable<TreeT> table(density.tree(), dims);
  const std::int64_t n = table.size();
  std::vector<double> sum(n, 0.0), worst(n, 0.0);
  std::vector<std::int64_t> count(n, 0);
  const GridT* grids[4] = {&tf, &ts, &rf, &rs};
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 16), [&](const auto& r) {
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      const auto b = table.coords(i);
      const openvdb::Coord origin(static_cast<int>(b[0] * kLeafDim), static_cast<int>(b[1] * kLeafDim),
                                  static_cast<int>(b[2] * kLeafDim));
      const LeafT* l[4];
      bool any = false;
      for (int q = 0; q < 4; ++q) {
        l[q] = grids[q]->tree().probeConstLeaf(origin);
        any = any || l[q];
      }
      if (!any) continue;  // all four hold the density's constant
      const auto& e = table.at(i);
      const int w[3] = {blockExtent(b[0], dims[0]), blockExtent(b[1], dims[1]), blockExtent(b[2], dims[2])};
      for (int x = 0; x < w[0]; ++x)
        for (int y = 0; y < w[1]; ++y)
          for (int z = 0; z < w[2]; ++z) {
            const auto k = static_cast<openvdb::Index>(leafOffset(x, y, z));
            double val[4];
            for (int q = 0; q < 4; ++q)
              val[q] = l[q] ? static_cast<double>(l[q]->getValue(k))
                            : static_cast<double>(grids[q]->tree().getValue(origin.offsetBy(x, y, z)));
            const double v = static_cast<double>(BlockTable<TreeT>::voxel(e, x, y, z));
            const double df = std::abs(val[0] - val[2]), ds = std::abs(val[1] - val[3]);
            worst[i] = std::max({worst[i], df, ds});
            if (val[2] != v || val[3] != v) {
              sum[i] += df + ds;
              count[i] += 2;
            }
          }
    }
  });
  LhError out;
  double total = 0.0;
  std::int64_t values = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    total += sum[i];
    values += count[i];
    out.maxAbs = std::max(out.maxAbs, worst[i]);
  }
  out.voxels = values / 2;
  out.meanAbs = values ? total / static_cast<double>(values) : 0.0;
  return out;
}


}  // namespace

LhError lhError(const LhVolume& test, const LhVolume& reference, const Volume& volume) {
  if (test.impl().storage != volume.info().storage || reference.impl().storage != volume.info().storage ||
      test.impl().dims != volume.scan().dims || reference.impl().dims != volume.scan().dims)
    throw std::invalid_argument("lhError: LH volumes of different scans");
  return visitGrid(volume, [&](const auto& density) {
    using GridT = std::decay_t<decltype(density)>;
    const auto& t = test.impl();
    const auto& r = reference.impl();
    return errorTyped(density, static_cast<const GridT&>(*t.first), static_cast<const GridT&>(*t.second),
                      static_cast<const GridT&>(*r.first), static_cast<const GridT&>(*r.second), volume);
  });
}

void writeLhVdb(const LhVolume& lh, const Volume& volume, const std::string& path, io::Interrupter* progress) {
  initializeGrids();
  const auto& impl = lh.impl();
  const auto& scan = volume.scan();
  // L, then H, each made as a float grid of the values as read when its turn to be written comes.
  auto makeGrid = [&](bool first) -> openvdb::GridBase::ConstPtr {
    openvdb::FloatGrid::Ptr g = visitLhGrids(lh, [&](const auto& f, const auto& s) {
      return floatGridAsRead(first ? f : s, impl.offset, impl.scale);
    });
    g->insertMeta("ctvdb_version", openvdb::StringMetadata(CTVDB_VERSION));
    g->insertMeta("ctvdb_lh_threshold", openvdb::DoubleMetadata(impl.threshold));
    g->insertMeta("ctvdb_lh_step", openvdb::DoubleMetadata(impl.stepSize));
    g->insertMeta("ctvdb_lh_max_steps", openvdb::Int32Metadata(impl.maxSteps));
    g->insertMeta("ctvdb_lh_traced_voxels", openvdb::Int64Metadata(impl.traced));
    g->insertMeta("ctvdb_dims",
                  openvdb::Vec3IMetadata(openvdb::Vec3i(int(scan.dims[0]), int(scan.dims[1]), int(scan.dims[2]))));
    g->insertMeta("ctvdb_min", openvdb::DoubleMetadata(volume.info().minValue));
    g->insertMeta("ctvdb_max", openvdb::DoubleMetadata(volume.info().maxValue));
    g->insertMeta("ctvdb_content_hash", openvdb::StringMetadata(std::to_string(volume.info().contentHash)));
    g->insertMeta("units", openvdb::StringMetadata(scan.units));
    return g;
  };
  const std::vector<GridMaker> grids{[&] { return makeGrid(true); }, [&] { return makeGrid(false); }};
  writeGridsAtomically(path, grids, progress);
}

}  // namespace ctvdb::sparse
