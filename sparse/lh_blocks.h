// The definition of lhTyped (sparse/lh_typed.h): mirrored LH values block by block, in named
// steps: a block's pair of traces per voxel (BlockLh, with the Tracer along the gradient), the
// two output trees (LhTrees), the LhVolume they make (makeLhImpl). Included only by the TUs that
// instantiate it (sparse/lh_uint8.cpp, lh_uint16.cpp, lh_float.cpp).
#pragma once
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "sparse/block_gradient.h"
#include "sparse/density_bins.h"
#include "sparse/leaf_layout.h"
#include "sparse/lh_lanes_avx2.h"
#include "sparse/lh_trace.h"
#include "sparse/lh_typed.h"
#include "sparse/parallel_cancel.h"
#include "sparse/sample_window.h"
#include "sparse/trilinear_sampler.h"

namespace ctvdb::sparse {
namespace lh_detail {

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
      : sampler_(table, scale), c_(scale), vectorLanes_(o.vectorLanes && lhLanesAvx2()) {
    for (int a = 0; a < 3; ++a) {
      c_.invSpacing[a] = 1.0 / spacing[a];
      c_.hi[a] = static_cast<double>(table.dims()[a] - 1);
    }
    c_.threshold2 = threshold * threshold;
    c_.step = o.stepSize;
    c_.maxSteps = o.maxSteps;
  }

  // Steps the traces until each has ended, kLanes side by side: when one ends, the next waiting
  // trace takes its place. Every trace takes exactly the steps it would take alone. Each phase of
  // a step (advance, sample, settle) runs for all lanes in turn, so the core overlaps the lanes'
  // long dependency chains (sample -> gradient -> normalised step -> sample).
  // With vector lanes (LhOptions::vectorLanes, on a CPU with AVX2), four at a time in vectors
  // (sparse/lh_lanes_avx2.h), the same bits.
  template <int N>
  void run(Trace (&traces)[N], const SampleWindow<TreeT>& window) const {
#ifdef CTVDB_LH_AVX2
    if (vectorLanes_) {
      runLanesAvx2(traces, window, c_, [this](const double (&p)[3]) { return sampler_.sample(p[0], p[1], p[2]); });
      return;
    }
#endif
    Trace* lane[kLanes] = {};
    int steps[kLanes] = {}, waiting = 0, active = 0;
    auto refill = [&](int l) {
      active -= lane[l] != nullptr;
      lane[l] = nullptr;
      steps[l] = 0;
      for (; waiting < N && !lane[l]; ++waiting)
        if (!traces[waiting].done) lane[l] = &traces[waiting];
      active += lane[l] != nullptr;
    };
    for (int l = 0; l < kLanes; ++l) refill(l);
    while (active > 0) {
      double next[kLanes][3];
      bool moved[kLanes];
      TrilinearSample x[kLanes];
      for (int l = 0; l < kLanes; ++l) moved[l] = lane[l] && advance(*lane[l], next[l]);
      for (int l = 0; l < kLanes; ++l)
        if (moved[l]) x[l] = sample(next[l], window);
      for (int l = 0; l < kLanes; ++l) {
        if (!lane[l]) continue;
        const bool goesOn = moved[l] && settle(*lane[l], next[l], x[l]) && !atLimit(*lane[l], ++steps[l]);
        if (!goesOn) refill(l);
      }
    }
  }

 private:
  static constexpr int kLanes = 3;

  // The position of trace t's next sample; false (and t ended) when it has no direction left or
  // the step would leave the scan.
  bool advance(Trace& t, double (&next)[3]) const {
    // The world gradient direction in index space, normalised there.
    double d[3], n2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      d[a] = t.g[a] * c_.invSpacing[a];
      n2 += d[a] * d[a];
    }
    const double n = std::sqrt(n2);
    if (!(n > 0.0) || !std::isfinite(n)) {
      t.endLimited();
      return false;
    }
    const double k = t.sign * c_.step / n;
    for (int a = 0; a < 3; ++a) {
      next[a] = t.pos[a] + k * d[a];
      if (!(next[a] >= 0.0 && next[a] <= c_.hi[a])) {  // the edge
        t.endLimited();
        return false;
      }
    }
    return true;
  }

  // The sample at p: from `window` where it holds it (the same values), else from the block table.
  TrilinearSample sample(const double (&p)[3], const SampleWindow<TreeT>& window) const {
    TrilinearSample x;
    if (!window.sample(p[0], p[1], p[2], c_.scale, &x)) x = sampler_.sample(p[0], p[1], p[2]);
    return x;
  }

  // Trace t moves to `next`, where sample x was taken; false (and t ended) at a homogeneous sample.
  bool settle(Trace& t, const double (&next)[3], const TrilinearSample& x) const {
    // |g| < threshold, compared squared.
    if (x.magnitude2 < c_.threshold2 || x.magnitude2 == 0.0) {
      t.endHomogeneous(x.value);
      return false;
    }
    if (x.magnitude2 < t.bestMag2) {
      t.bestMag2 = x.magnitude2;
      t.bestValue = x.value;
    }
    for (int a = 0; a < 3; ++a) {
      t.pos[a] = next[a];
      t.g[a] = x.gradient[a];
    }
    return true;
  }

  // True (and t ended) when trace t has taken the most steps it may.
  bool atLimit(Trace& t, int steps) const {
    if (steps < c_.maxSteps) return false;
    t.endLimited();
    return true;
  }

  TrilinearSampler<TreeT> sampler_;
  TraceConstants c_;
  bool vectorLanes_;
};

struct LocalCounts {
  std::vector<std::uint64_t> histogram = std::vector<std::uint64_t>(65536, 0);
  std::int64_t traced = 0, limited = 0;
};

// Step 1 of lhTyped: the LH pair of one block's voxels, in stored units, into two buffers in
// leaf order, with the block's histogram entries and trace counts.
template <typename TreeT>
class BlockLh {
 public:
  using ValueT = typename TreeT::ValueType;
  using W = GatherType<ValueT>;
  static_assert(kLeafLog2 == 3, "the offsets below are those of 8^3 blocks");

  // Gradients are in stored units, the threshold in values as read.
  BlockLh(const BlockTable<TreeT>& table, const Volume& volume, double threshold, const LhOptions& o)
      : table_(table),
        scale_(volume.scan().spacing),
        bins_(volume.info()),
        storedThreshold_(threshold / volume.info().scale),
        tracer_(table, scale_, volume.scan().spacing, storedThreshold_, o) {}

  // A flat block (constant, with constant face neighbours) holds (c, c): its voxels go to the
  // histogram's diagonal and the output trees keep it as it is. False for any other block.
  bool addFlat(std::int64_t i, LocalCounts& counts) const {
    const auto b = table_.coords(i);
    if (!isFlatBlock(table_, b[0], b[1], b[2])) return false;
    const auto& dims = table_.dims();
    const std::int64_t count = std::int64_t(blockExtent(b[0], dims[0])) * blockExtent(b[1], dims[1]) * blockExtent(b[2], dims[2]);
    const int bin = bins_(table_.at(i).value);
    counts.histogram[static_cast<std::size_t>(bin) * 256 + bin] += static_cast<std::uint64_t>(count);
    return true;
  }

  // Every voxel of block i: (v, v) below the threshold, else the two traces, mirrored. Returns
  // whether a value differs from the block's constant (for a block that is not a leaf).
  bool trace(std::int64_t i, LocalCounts& counts, SampleWindow<TreeT>& window, ValueT* first, ValueT* second) const {
    const auto b = table_.coords(i);
    PaddedBlock<W> p;
    gatherPadded(table_, b[0], b[1], b[2], p);
    constexpr int sx = PaddedBlock<W>::kSide * PaddedBlock<W>::kSide, sy = PaddedBlock<W>::kSide;
    Boundary group(table_.at(i).value);
    bool windowReady = false;
    for (int x = 1; x <= p.extent[0]; ++x)
      for (int y = 1; y <= p.extent[1]; ++y) {
        const W* c = &p.v[PaddedBlock<W>::at(x, y, 0)];
        for (int z = 1; z <= p.extent[2]; ++z) {
          const double d[3] = {static_cast<double>(c[z + sx] - c[z - sx]), static_cast<double>(c[z + sy] - c[z - sy]),
                               static_cast<double>(c[z + 1] - c[z - 1])};
          double g[3];
          for (int a = 0; a < 3; ++a) g[a] = scale_.exactReciprocal ? d[a] * scale_.reciprocal[a] : d[a] / scale_.twice[a];
          const double mag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
          const int idx = leafOffset(x - 1, y - 1, z - 1);
          const ValueT v = static_cast<ValueT>(c[z]);
          if (mag < storedThreshold_ || mag == 0.0) {
            first[idx] = second[idx] = v;
            const int bin = bins_(v);
            counts.histogram[static_cast<std::size_t>(bin) * 256 + bin]++;
            continue;
          }
          if (!windowReady) {
            window.gather(table_, b[0], b[1], b[2]);
            windowReady = true;
          }
          const double pos[3] = {static_cast<double>(b[0] * kLeafDim + x - 1), static_cast<double>(b[1] * kLeafDim + y - 1),
                                 static_cast<double>(b[2] * kLeafDim + z - 1)};
          if (group.add(idx, pos, g, mag, static_cast<double>(c[z]))) traceGroup(group, window, counts, first, second);
        }
      }
    traceGroup(group, window, counts, first, second);
    return group.changed;
  }

 private:
  // The boundary voxels of a block waiting to be traced, up to kGroup at a time: the two traces
  // of each go to Tracer::run together, which keeps its lanes busy from the group's queue.
  static constexpr int kGroup = 32;
  struct Boundary {
    explicit Boundary(ValueT c) : constant(c) {}
    // Adds a voxel; true when the group is full.
    bool add(int idx, const double pos[3], const double g[3], double mag, double v) {
      index[count] = idx;
      value[count] = v;
      traces[2 * count] = Trace(pos, g, mag, v, +1.0);
      traces[2 * count + 1] = Trace(pos, g, mag, v, -1.0);
      return ++count == kGroup;
    }
    ValueT constant;
    bool changed = false;
    int count = 0;
    int index[kGroup];
    double value[kGroup];
    Trace traces[2 * kGroup] = {};  // + and - of each voxel; unused ones are done
  };

  // Traces the group's voxels and stores their pairs, mirrored (the first value is the voxel's own
  // side); empties the group.
  void traceGroup(Boundary& group, const SampleWindow<TreeT>& window, LocalCounts& counts, ValueT* first, ValueT* second) const {
    if (group.count == 0) return;
    for (int k = 2 * group.count; k < 2 * kGroup; ++k) group.traces[k].done = true;
    tracer_.run(group.traces, window);
    for (int k = 0; k < group.count; ++k) {
      const Trace& high = group.traces[2 * k];
      const Trace& low = group.traces[2 * k + 1];
      counts.traced++;
      counts.limited += int(high.limited) + int(low.limited);
      const bool lowSide = group.value[k] < 0.5 * (low.result + high.result);
      const ValueT f = toStored<ValueT>(lowSide ? low.result : high.result);
      const ValueT sc = toStored<ValueT>(lowSide ? high.result : low.result);
      first[group.index[k]] = f;
      second[group.index[k]] = sc;
      group.changed = group.changed || !(f == group.constant) || !(sc == group.constant);
      counts.histogram[static_cast<std::size_t>(bins_(sc)) * 256 + bins_(f)]++;
    }
    group.count = 0;
  }

  const BlockTable<TreeT>& table_;
  GradientScale scale_;
  DensityBins<ValueT> bins_;
  double storedThreshold_;
  Tracer<TreeT> tracer_;
};

// Step 2 of lhTyped: the two output trees. They start as deep copies of the density tree (tiles
// and flat blocks hold (c, c)); a block's values go into its leaves there, or into new leaves
// for a constant block whose values changed, added serially after the loop (and freed with the
// trees when it is cancelled).
template <typename TreeT>
class LhTrees {
 public:
  using LeafT = typename TreeT::LeafNodeType;
  using ValueT = typename TreeT::ValueType;

  LhTrees(const TreeT& density, const BlockTable<TreeT>& table)
      : table_(table), first_(std::make_shared<TreeT>(density)), second_(std::make_shared<TreeT>(density)) {
    const auto n = static_cast<std::size_t>(table.size());
    leafFirst_ = leavesByBlock(*first_);
    leafSecond_ = leavesByBlock(*second_);
    newFirst_.resize(n);
    newSecond_.resize(n);
  }

  // Block i's values (leaf order, `extent` voxels inside the scan); a constant block that did
  // not change keeps its tile. Each block is stored by one task.
  void store(std::int64_t i, bool changed, const ValueT* first, const ValueT* second) {
    LeafT* lf = leafFirst_[i];
    LeafT* ls = leafSecond_[i];
    const auto b = table_.coords(i);
    const int e[3] = {blockExtent(b[0], table_.dims()[0]), blockExtent(b[1], table_.dims()[1]),
                      blockExtent(b[2], table_.dims()[2])};
    if (!lf) {
      if (!changed) return;
      const openvdb::Coord origin(static_cast<int>(b[0] * kLeafDim), static_cast<int>(b[1] * kLeafDim),
                                  static_cast<int>(b[2] * kLeafDim));
      newFirst_[i] = std::make_unique<LeafT>(origin, table_.at(i).value, false);
      newSecond_[i] = std::make_unique<LeafT>(origin, table_.at(i).value, false);
      lf = newFirst_[i].get();
      ls = newSecond_[i].get();
      forVoxels(e, [&](int k) {
        lf->setValueOn(static_cast<openvdb::Index>(k));
        ls->setValueOn(static_cast<openvdb::Index>(k));
      });
    }
    ValueT* df = lf->buffer().data();
    ValueT* ds = ls->buffer().data();
    forVoxels(e, [&](int k) {
      df[k] = first[k];
      ds[k] = second[k];
    });
  }

  // After the loop: the new leaves join the trees, in block order.
  void addNewLeaves() {
    for (std::size_t i = 0; i < newFirst_.size(); ++i) {
      if (newFirst_[i]) first_->addLeaf(newFirst_[i].release());
      if (newSecond_[i]) second_->addLeaf(newSecond_[i].release());
    }
  }

  // A chunk keeps only its own block layers [bz0, bz1) (whole leaves, no halo).
  void clipToLayers(std::int64_t bz0, std::int64_t bz1) {
    const auto& dims = table_.dims();
    const openvdb::CoordBBox own(openvdb::Coord(-kLeafDim, -kLeafDim, static_cast<int>(bz0 * kLeafDim)),
                                 openvdb::Coord(static_cast<int>(dims[0] + kLeafDim), static_cast<int>(dims[1] + kLeafDim),
                                                static_cast<int>(bz1 * kLeafDim - 1)));
    first_->clip(own);
    second_->clip(own);
  }

  std::shared_ptr<TreeT> first() const { return first_; }
  std::shared_ptr<TreeT> second() const { return second_; }

 private:
  std::vector<LeafT*> leavesByBlock(TreeT& tree) const {
    std::vector<LeafT*> out(static_cast<std::size_t>(table_.size()), nullptr);
    for (auto leaf = tree.beginLeaf(); leaf; ++leaf) {
      const openvdb::Coord c = leaf->origin();
      if (table_.inside(blockOf(c.x()), blockOf(c.y()), blockOf(c.z())))
        out[table_.index(blockOf(c.x()), blockOf(c.y()), blockOf(c.z()))] = leaf.getLeaf();
    }
    return out;
  }
  template <typename F>
  static void forVoxels(const int (&e)[3], F&& f) {
    for (int x = 0; x < e[0]; ++x)
      for (int y = 0; y < e[1]; ++y)
        for (int z = 0; z < e[2]; ++z) f(leafOffset(x, y, z));
  }

  const BlockTable<TreeT>& table_;
  std::shared_ptr<TreeT> first_, second_;
  std::vector<LeafT*> leafFirst_, leafSecond_;
  std::vector<std::unique_ptr<LeafT>> newFirst_, newSecond_;
};

// Step 3 of lhTyped: the LhVolume of the two trees, the counters summed over the threads.
template <typename GridT>
std::shared_ptr<LhVolume::Impl> makeLhImpl(const GridT& density, const LhTrees<typename GridT::TreeType>& trees,
                                           const VolumeInfo& info, const tbb::enumerable_thread_specific<LocalCounts>& local,
                                           double threshold, const LhOptions& o) {
  auto impl = std::make_shared<LhVolume::Impl>();
  auto makeGrid = [&](std::shared_ptr<typename GridT::TreeType> tree, const char* name) {
    auto g = GridT::create(tree);
    g->setTransform(density.transform().copy());
    g->setName(name);
    return g;
  };
  impl->first = makeGrid(trees.first(), "lh_first");
  impl->second = makeGrid(trees.second(), "lh_second");
  impl->storage = info.storage;
  impl->offset = info.offset;
  impl->scale = info.scale;
  impl->dims = info.scan.dims;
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


}  // namespace lh_detail

// LH of the blocks of layers [bz0, bz1) of `volume` (which holds them and their halo): every
// block traced in parallel (cancellable: nothing is kept when the interrupter stops it), then
// the new leaves added in block order.
template <typename GridT>
std::shared_ptr<LhVolume::Impl> lhTyped(const GridT& grid, const Volume& volume, std::int64_t bz0, std::int64_t bz1,
                                        double threshold, const LhOptions& o, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  using ValueT = typename TreeT::ValueType;
  const BlockTable<TreeT> table(grid.tree(), volume.scan().dims);
  const lh_detail::BlockLh<TreeT> blockLh(table, volume, threshold, o);
  lh_detail::LhTrees<TreeT> trees(grid.tree(), table);
  tbb::enumerable_thread_specific<lh_detail::LocalCounts> local;
  tbb::enumerable_thread_specific<SampleWindow<TreeT>> windows;
  const std::int64_t perLayer = table.blocks()[0] * table.blocks()[1];
  cancellableFor<std::int64_t>(bz0 * perLayer, bz1 * perLayer, 16, progress, [&](const auto& r) {
    lh_detail::LocalCounts& counts = local.local();
    SampleWindow<TreeT>& window = windows.local();
    ValueT first[kLeafVoxels], second[kLeafVoxels];
    for (std::int64_t i = r.begin(); i != r.end(); ++i) {
      if (blockLh.addFlat(i, counts)) continue;
      const bool changed = blockLh.trace(i, counts, window, first, second);
      trees.store(i, changed, first, second);
    }
  });
  trees.addNewLeaves();
  if (bz0 > 0 || bz1 * perLayer < table.size()) trees.clipToLayers(bz0, bz1);
  return lh_detail::makeLhImpl(grid, trees, volume.info(), local, threshold, o);
}

}  // namespace ctvdb::sparse
