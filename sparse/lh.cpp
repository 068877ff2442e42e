#include "sparse/lh.h"

#include <openvdb/io/File.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <sys/stat.h>
#include <type_traits>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/sub_progress.h"
#include "sparse/block_gradient.h"
#include "sparse/leaf_stats.h"
#include "sparse/density_bins.h"
#include "sparse/float_grid_copy.h"
#include "sparse/lh_grid.h"
#include "sparse/sample_window.h"
#include "sparse/trilinear_sampler.h"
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


template <typename ValueT>
ValueT toStored(double x) {
  if constexpr (std::is_integral_v<ValueT>) {
    const double r = std::round(x);
    return static_cast<ValueT>(std::clamp(r, 0.0, static_cast<double>(std::numeric_limits<ValueT>::max())));
  } else {
    return static_cast<ValueT>(x);
  }
}

template <typename TreeT>
class Tracer {
 public:
  Tracer(const BlockTable<TreeT>& table, const GradientScale& scale, const std::array<double, 3>& spacing,
         double threshold, const LhOptions& o)
      : sampler_(table, scale), scale_(scale), threshold2_(threshold * threshold), step_(o.stepSize), maxSteps_(o.maxSteps) {
    for (int a = 0; a < 3; ++a) {
      invSpacing_[a] = 1.0 / spacing[a];
      hi_[a] = static_cast<double>(table.dims()[a] - 1);
    }
  }

  // The density (stored units) where the trace from p along sign * gradient ends. Samples come
  // from `window` where it holds them (the same values), else from the block table.
  double trace(const double p[3], const double g0[3], double mag0, double v0, double sign, const SampleWindow<TreeT>& window,
               bool* limited) const {
    double pos[3] = {p[0], p[1], p[2]}, g[3] = {g0[0], g0[1], g0[2]};
    double bestMag2 = mag0 * mag0, bestValue = v0;
    for (int s = 0; s < maxSteps_; ++s) {
      // The world gradient direction in index space, normalised there.
      double d[3], n2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        d[a] = g[a] * invSpacing_[a];
        n2 += d[a] * d[a];
      }
      const double n = std::sqrt(n2);
      if (!(n > 0.0) || !std::isfinite(n)) break;
      const double k = sign * step_ / n;
      double next[3];
      for (int a = 0; a < 3; ++a) {
        next[a] = pos[a] + k * d[a];
        if (!(next[a] >= 0.0 && next[a] <= hi_[a])) {  // the edge: the lowest-gradient sample so far
          *limited = true;
          return bestValue;
        }
      }
      TrilinearSample t;
      if (!window.sample(next[0], next[1], next[2], scale_, &t)) t = sampler_.sample(next[0], next[1], next[2]);
      // |g| < threshold, compared squared.
      if (t.magnitude2 < threshold2_ || t.magnitude2 == 0.0) return t.value;
      if (t.magnitude2 < bestMag2) {
        bestMag2 = t.magnitude2;
        bestValue = t.value;
      }
      for (int a = 0; a < 3; ++a) {
        pos[a] = next[a];
        g[a] = t.gradient[a];
      }
    }
    *limited = true;  // the step limit
    return bestValue;
  }

 private:
  TrilinearSampler<TreeT> sampler_;
  GradientScale scale_;
  double threshold2_, step_;
  int maxSteps_;
  double invSpacing_[3], hi_[3];
};

struct LocalCounts {
  std::vector<std::uint64_t> histogram = std::vector<std::uint64_t>(65536, 0);
  std::int64_t traced = 0, limited = 0;
};

template <typename GridT>
std::shared_ptr<LhVolume::Impl> lhTyped(const GridT& grid, const Volume& volume, std::int64_t bz0, std::int64_t bz1,
                                        double threshold, const LhOptions& o, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;
  using ValueT = typename TreeT::ValueType;
  using W = GatherType<ValueT>;
  const auto& dims = volume.scan().dims;
  const BlockTable<TreeT> table(grid.tree(), dims);
  const GradientScale scale(volume.scan().spacing);
  const VolumeInfo& info = volume.info();
  const DensityBins<ValueT> bins(info);
  // Gradients here are in stored units; the threshold is in values as read.
  const double storedThreshold = threshold / info.scale;
  const Tracer<TreeT> tracer(table, scale, volume.scan().spacing, storedThreshold, o);

  // The outputs start as deep copies of the density tree: tiles and flat blocks hold (c, c).
  auto firstTree = std::make_shared<TreeT>(grid.tree());
  auto secondTree = std::make_shared<TreeT>(grid.tree());
  const std::int64_t n = table.size();
  const std::int64_t perLayer = table.blocks()[0] * table.blocks()[1];
  const std::int64_t begin = bz0 * perLayer, end = bz1 * perLayer;  // the blocks of layers [bz0, bz1)
  std::vector<LeafT*> outFirst(n, nullptr), outSecond(n, nullptr);
  auto mapLeaves = [&](TreeT& tree, std::vector<LeafT*>& out) {
    for (auto leaf = tree.beginLeaf(); leaf; ++leaf) {
      const openvdb::Coord c = leaf->origin();
      if (table.inside(c.x() >> 3, c.y() >> 3, c.z() >> 3))
        out[table.index(c.x() >> 3, c.y() >> 3, c.z() >> 3)] = leaf.getLeaf();
    }
  };
  mapLeaves(*firstTree, outFirst);
  mapLeaves(*secondTree, outSecond);
  // New leaves for non-flat constant blocks whose values changed, added serially afterwards.
  std::vector<LeafT*> newFirst(n, nullptr), newSecond(n, nullptr);

  tbb::enumerable_thread_specific<LocalCounts> local;
  tbb::enumerable_thread_specific<SampleWindow<TreeT>> windows;
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(begin, end, 16), [&](const auto& r) {
    if (cancelled) return;
    LocalCounts& counts = local.local();
    auto& hist = counts.histogram;
    SampleWindow<TreeT>& window = windows.local();
    PaddedBlock<W> p;
    ValueT bufF[512], bufS[512];
    constexpr int sx = PaddedBlock<W>::kSide * PaddedBlock<W>::kSide, sy = PaddedBlock<W>::kSide;
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      const auto b = table.coords(i);
      const auto& entry = table.at(i);
      if (isFlatBlock(table, b[0], b[1], b[2])) {
        const std::int64_t count = std::min<std::int64_t>(8, dims[0] - b[0] * 8) *
                                   std::min<std::int64_t>(8, dims[1] - b[1] * 8) *
                                   std::min<std::int64_t>(8, dims[2] - b[2] * 8);
        const int bin = bins(entry.value);
        hist[static_cast<std::size_t>(bin) * 256 + bin] += static_cast<std::uint64_t>(count);
        continue;
      }
      gatherPadded(table, b[0], b[1], b[2], p);
      bool changed = false, windowReady = false;
      for (int x = 1; x <= p.extent[0]; ++x)
        for (int y = 1; y <= p.extent[1]; ++y) {
          const W* c = &p.v[PaddedBlock<W>::at(x, y, 0)];
          for (int z = 1; z <= p.extent[2]; ++z) {
            const double d[3] = {static_cast<double>(c[z + sx] - c[z - sx]), static_cast<double>(c[z + sy] - c[z - sy]),
                                 static_cast<double>(c[z + 1] - c[z - 1])};
            double g[3];
            for (int a = 0; a < 3; ++a) g[a] = scale.exactReciprocal ? d[a] * scale.reciprocal[a] : d[a] / scale.twice[a];
            const double mag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            const int idx = ((x - 1) << 6) | ((y - 1) << 3) | (z - 1);
            const ValueT v = static_cast<ValueT>(c[z]);
            if (mag < storedThreshold || mag == 0.0) {
              bufF[idx] = bufS[idx] = v;
              const int bin = bins(v);
              hist[static_cast<std::size_t>(bin) * 256 + bin]++;
              continue;
            }
            const double pos[3] = {static_cast<double>(b[0] * 8 + x - 1), static_cast<double>(b[1] * 8 + y - 1),
                                   static_cast<double>(b[2] * 8 + z - 1)};
            const double vd = static_cast<double>(c[z]);
            if (!windowReady) {
              window.gather(table, b[0], b[1], b[2]);
              windowReady = true;
            }
            bool limHigh = false, limLow = false;
            const double high = tracer.trace(pos, g, mag, vd, +1.0, window, &limHigh);
            const double low = tracer.trace(pos, g, mag, vd, -1.0, window, &limLow);
            counts.traced++;
            counts.limited += int(limHigh) + int(limLow);
            // Mirrored: the first value is the voxel's own side of the boundary.
            const bool lowSide = vd < 0.5 * (low + high);
            const ValueT f = toStored<ValueT>(lowSide ? low : high), s = toStored<ValueT>(lowSide ? high : low);
            bufF[idx] = f;
            bufS[idx] = s;
            changed = changed || !(f == entry.value) || !(s == entry.value);
            hist[static_cast<std::size_t>(bins(s)) * 256 + bins(f)]++;
          }
        }
      LeafT* lf = outFirst[i];
      LeafT* ls = outSecond[i];
      if (!lf) {
        if (!changed) continue;
        const openvdb::Coord origin(static_cast<int>(b[0] * 8), static_cast<int>(b[1] * 8), static_cast<int>(b[2] * 8));
        lf = newFirst[i] = new LeafT(origin, entry.value, false);
        ls = newSecond[i] = new LeafT(origin, entry.value, false);
        for (int x = 0; x < p.extent[0]; ++x)
          for (int y = 0; y < p.extent[1]; ++y)
            for (int z = 0; z < p.extent[2]; ++z) {
              const auto k = static_cast<openvdb::Index>((x << 6) | (y << 3) | z);
              lf->setValueOn(k);
              ls->setValueOn(k);
            }
      }
      ValueT* df = lf->buffer().data();
      ValueT* ds = ls->buffer().data();
      for (int x = 0; x < p.extent[0]; ++x)
        for (int y = 0; y < p.extent[1]; ++y)
          for (int z = 0; z < p.extent[2]; ++z) {
            const int k = (x << 6) | (y << 3) | z;
            df[k] = bufF[k];
            ds[k] = bufS[k];
          }
    }
    const std::int64_t dn = done.fetch_add(r.size()) + r.size();
    if (progress && progress->wasInterrupted(io::percentOf(dn, end - begin))) cancelled = true;
  });
  if (cancelled) {
    for (std::int64_t i = 0; i < n; ++i) {
      delete newFirst[i];
      delete newSecond[i];
    }
    throw io::Cancelled();
  }
  for (std::int64_t i = 0; i < n; ++i) {
    if (newFirst[i]) firstTree->addLeaf(newFirst[i]);
    if (newSecond[i]) secondTree->addLeaf(newSecond[i]);
  }
  if (begin > 0 || end < n) {  // a chunk: keep only its own layers (whole leaves, no halo)
    const openvdb::CoordBBox own(openvdb::Coord(-8, -8, static_cast<int>(bz0 * 8)),
                                 openvdb::Coord(static_cast<int>(dims[0] + 8), static_cast<int>(dims[1] + 8),
                                                static_cast<int>(bz1 * 8 - 1)));
    firstTree->clip(own);
    secondTree->clip(own);
  }

  auto impl = std::make_shared<LhVolume::Impl>();
  auto makeGrid = [&](std::shared_ptr<TreeT> tree, const char* name) {
    auto g = GridT::create(tree);
    g->setTransform(grid.transform().copy());
    g->setName(name);
    return g;
  };
  impl->first = makeGrid(firstTree, "lh_first");
  impl->second = makeGrid(secondTree, "lh_second");
  impl->storage = info.storage;
  impl->offset = info.offset;
  impl->scale = info.scale;
  impl->dims = dims;
  impl->histogram.assign(65536, 0);
  // Integer sums: the merge order cannot change the result.
  for (const auto& c : local) {
    for (std::size_t k = 0; k < c.histogram.size(); ++k) impl->histogram[k] += c.histogram[k];
    impl->traced += c.traced;
    impl->limited += c.limited;
  }
  impl->threshold = threshold;
  impl->stepSize = o.stepSize;
  impl->maxSteps = o.maxSteps;
  return impl;
}

}  // namespace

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
  return static_cast<std::int64_t>(std::ceil(reach / 8.0));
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
  const std::int64_t halo = lhHaloLayers(options);
  const std::int64_t count = static_cast<std::int64_t>(plan.chunks.size());
  std::shared_ptr<LhVolume::Impl> total;
  if (progress) progress->start("LH values");
  for (std::int64_t c = 0; c < count; ++c) {
    const auto& chunk = plan.chunks[c];
    const auto w = chunkWindow(header.info(), chunk, halo);
    const Volume window = chunks.window(w[0], w[1]);
    io::SubProgress sub(progress, static_cast<int>(100 * c / count), static_cast<int>(100 * (c + 1) / count));
    auto part = visitGrid(window, [&](const auto& grid) {
      return lhTyped(grid, window, chunk[0], chunk[1], threshold, options, sub.get());
    });
    if (onChunk) onChunk(LhVolume(part), chunk[0] * 8, std::min(chunk[1] * 8, header.scan().dims[2]));
    if (!total) {
      total = part;
      if (count > 1) {  // the grids of more than one chunk are not kept
        total->first = total->first->copyGridWithNewTree();
        total->second = total->second->copyGridWithNewTree();
      }
      continue;
    }
    // Integer sums: the same whatever the chunks.
    for (std::size_t k = 0; k < total->histogram.size(); ++k) total->histogram[k] += part->histogram[k];
    total->traced += part->traced;
    total->limited += part->limited;
  }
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
      const openvdb::Coord origin(static_cast<int>(b[0] * 8), static_cast<int>(b[1] * 8), static_cast<int>(b[2] * 8));
      const LeafT* l[4];
      bool any = false;
      for (int q = 0; q < 4; ++q) {
        l[q] = grids[q]->tree().probeConstLeaf(origin);
        any = any || l[q];
      }
      if (!any) continue;  // all four hold the density's constant
      const auto& e = table.at(i);
      const int w[3] = {static_cast<int>(std::min<std::int64_t>(8, dims[0] - b[0] * 8)),
                        static_cast<int>(std::min<std::int64_t>(8, dims[1] - b[1] * 8)),
                        static_cast<int>(std::min<std::int64_t>(8, dims[2] - b[2] * 8))};
      for (int x = 0; x < w[0]; ++x)
        for (int y = 0; y < w[1]; ++y)
          for (int z = 0; z < w[2]; ++z) {
            const auto k = static_cast<openvdb::Index>((x << 6) | (y << 3) | z);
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
  const std::vector<openvdb::FloatGrid::Ptr> floats = visitLhGrids(lh, [&](const auto& f, const auto& s) {
    return std::vector<openvdb::FloatGrid::Ptr>{floatGridAsRead(f, impl.offset, impl.scale), floatGridAsRead(s, impl.offset, impl.scale)};
  });
  openvdb::GridCPtrVec grids;
  const auto& scan = volume.scan();
  for (const auto& g : floats) {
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
    grids.push_back(g);
  }
  writeGridsAtomically(path, grids, progress);
}

}  // namespace ctvdb::sparse
