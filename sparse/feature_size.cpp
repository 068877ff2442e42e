#include "sparse/feature_size.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <vector>

#include "sparse/block_components.h"
#include "sparse/block_labels.h"
#include "sparse/block_table.h"
#include "sparse/density_bins.h"
#include "sparse/leaf_layout.h"
#include "sparse/parallel_cancel.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

int FeatureSize::sizeBin(float tag, std::int64_t minSize, std::int64_t maxSize) {
  if (tag == 0.0f) return 0;
  if (tag == kTooBig) return 255;
  const double t = (static_cast<double>(tag) - static_cast<double>(minSize)) * 254.0 /
                   static_cast<double>(maxSize - minSize + 1);
  return 1 + std::clamp(static_cast<int>(t), 0, 253);
}

bool FeatureSize::blockTag(std::int64_t b, float* out) const {
  const auto [first, last] = nodesOfBlock(b);
  const float t = tag(nodeRegion_[first]);
  for (std::size_t node = first + 1; node < last; ++node)
    if (tag(nodeRegion_[node]) != t) return false;
  *out = t;
  return true;
}

std::int64_t FeatureSize::labelBytes() const {
  std::int64_t bytes = 0;
  for (const BlockLabels& l : mixedLabels_) bytes += l.bytes();
  return bytes;
}

namespace {

// Material class of a stored value.
template <typename ValueT>
class ClassOf {
 public:
  ClassOf(const std::vector<double>& thresholds, const VolumeInfo& info) : thresholds_(thresholds), info_(info) {
    if constexpr (std::is_integral_v<ValueT>) {
      lut_.resize(std::size_t(1) << (8 * sizeof(ValueT)));
      for (std::size_t s = 0; s < lut_.size(); ++s) lut_[s] = classOfValue(info.toValue(static_cast<double>(s)));
    }
  }
  std::uint8_t operator()(ValueT stored) const {
    if constexpr (std::is_integral_v<ValueT>) return lut_[static_cast<std::size_t>(stored)];
    else return classOfValue(info_.toValue(static_cast<double>(stored)));
  }
  std::uint8_t classOfValue(double v) const {
    std::uint8_t c = 0;
    while (c < thresholds_.size() && v >= thresholds_[c]) ++c;
    return c;
  }

 private:
  std::vector<double> thresholds_;
  VolumeInfo info_;
  std::vector<std::uint8_t> lut_;
};

// The 3 (6-connected) or 13 (26-connected) neighbour offsets that come after a voxel.
// The neighbour offsets: all 6 or 26, or only the 3 or 13 that come after a voxel.
std::vector<std::array<int, 3>> neighbourOffsets(bool connectivity26, bool forwardOnly) {
  std::vector<std::array<int, 3>> out;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const bool forward = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (n == 0 || (forwardOnly && !forward)) continue;
        if (connectivity26 || n == 1) out.push_back({dx, dy, dz});
      }
  return out;
}

// One region inside one block.
struct LocalRegion {
  std::uint32_t size = 0;          // voxels
  std::uint8_t materialClass = 0;
  std::uint8_t border = 0;         // reaches the edge of the scan
};

// One block's local regions (phase A), kept for every block of the scan while its labelling is
// built, so 24 bytes: the first region inline (most blocks are uniform, one region) and, for a
// block of several, one allocation of the rest, of its exact size (three growing vectors a block
// cost 27 million allocations on a sparse 4.6e9-voxel scan, most of the feature-size time, and
// 136 bytes a block).
struct BlockRegions {
  BlockLabels local;  // empty: uniform
  std::unique_ptr<LocalRegion[]> rest;
  std::uint32_t firstSize = 0;
  std::uint8_t firstClass = 0, firstBorder = 0;
  std::uint16_t count = 1;
  LocalRegion region(int l) const { return l == 0 ? LocalRegion{firstSize, firstClass, firstBorder} : rest[l - 1]; }
  void setFirst(const LocalRegion& r) {
    firstSize = r.size;
    firstClass = r.materialClass;
    firstBorder = r.border;
  }
};
static_assert(sizeof(BlockRegions) == 24, "a block's regions while a labelling is built");

// The block grid of the scan, for the phases that need no voxels.
struct BlockGeometry {
  std::array<std::int64_t, 3> dims_, blocks_;
  const std::array<std::int64_t, 3>& dims() const { return dims_; }
  bool inside(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    return bx >= 0 && by >= 0 && bz >= 0 && bx < blocks_[0] && by < blocks_[1] && bz < blocks_[2];
  }
  std::int64_t index(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    return (bz * blocks_[1] + by) * blocks_[0] + bx;
  }
  std::array<std::int64_t, 3> coords(std::int64_t i) const {
    return {i % blocks_[0], (i / blocks_[0]) % blocks_[1], i / (blocks_[0] * blocks_[1])};
  }
};

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
  }
  std::uint32_t find(std::uint32_t x) {
    for (;;) {
      std::uint32_t p = parent_[x].load(std::memory_order_relaxed);
      if (p == x) return x;
      const std::uint32_t gp = parent_[p].load(std::memory_order_relaxed);
      if (gp != p) parent_[x].compare_exchange_weak(p, gp, std::memory_order_relaxed);  // path halving
      x = gp;
    }
  }
  std::uint32_t parent(std::uint32_t x) const { return parent_[x].load(std::memory_order_relaxed); }
  // Links the larger root under the smaller, so every set's root is its smallest node whatever
  // the order of the unions.
  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      std::uint32_t expected = a;
      if (parent_[a].compare_exchange_strong(expected, b, std::memory_order_acq_rel)) return;
    }
  }

 private:
  std::vector<std::atomic<std::uint32_t>> parent_;
};

// Whether phase A reads block b's voxels: its values span two classes, or it is constant (a tile
// or the background, whose class is its value's). Else the block is one region of one class.
template <typename ValueT>
bool voxelsNeeded(const LeafStats& stats, const ClassOf<ValueT>& classOf, std::int64_t b) {
  return stats.minValue[b] == stats.maxValue[b] ||
         classOf.classOfValue(stats.minValue[b]) != classOf.classOfValue(stats.maxValue[b]);
}

// Phase A for the blocks of layers [bz0, bz1): regions inside each block. Needs no halo. `only`:
// the blocks the window holds (null: all).
template <typename TreeT>
void blockRegions(const BlockTable<TreeT>& table, std::int64_t bz0, std::int64_t bz1, const LeafStats& stats,
                  const ClassOf<typename TreeT::ValueType>& classOf, bool connectivity26,
                  std::vector<BlockRegions>& blocks, const BlockSelection* only, io::Interrupter* progress) {
  using ValueT = typename TreeT::ValueType;
  const auto& dims = table.dims();
  const auto& nb = table.blocks();
  const std::int64_t perLayer = nb[0] * nb[1];
  cancellableFor<std::int64_t>(bz0 * perLayer, bz1 * perLayer, 64, progress, [&](const auto& r) {
    std::uint8_t cls[512];
    LocalRegion regions[512];
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      const auto bc = table.coords(b);
      int w[3];
      for (int a = 0; a < 3; ++a) w[a] = static_cast<int>(std::min<std::int64_t>(8, dims[a] - bc[a] * 8));
      const bool atBorder = bc[0] == 0 || bc[1] == 0 || bc[2] == 0 || (bc[0] + 1) * 8 >= dims[0] ||
                            (bc[1] + 1) * 8 >= dims[1] || (bc[2] + 1) * 8 >= dims[2];
      BlockRegions& out = blocks[b];
      const auto& e = table.at(b);
      const std::uint8_t lo = classOf.classOfValue(stats.minValue[b]), hi = classOf.classOfValue(stats.maxValue[b]);
      // A block left out of the window (voxelsNeeded: false) is a leaf of one class.
      const bool leaf = e.leaf || (only && !only->contains(bc[0], bc[1], bc[2]));
      if (!e.leaf || lo == hi) {  // the exact pre-discard: one class, one node
        out.setFirst({static_cast<std::uint32_t>(w[0] * w[1] * w[2]), leaf ? lo : classOf(e.value),
                      static_cast<std::uint8_t>(atBorder)});
        continue;
      }
      const ValueT* data = e.leaf->buffer().data();
      for (int o = 0; o < 512; ++o) {
        const int x = o >> 6, y = (o >> 3) & 7, z = o & 7;
        cls[o] = x < w[0] && y < w[1] && z < w[2] ? classOf(data[o]) : kNoClass;
      }
      std::uint16_t label[512], first[512];
      const int count = labelBlockComponents(cls, connectivity26, label, first);
      for (int k = 0; k < count; ++k) regions[k] = LocalRegion{0, cls[first[k]], 0};
      for (int o = 0; o < 512; ++o) {
        if (cls[o] == kNoClass) {
          label[o] = 0;
          continue;
        }
        regions[label[o]].size++;
      }
      if (atBorder)
        for (int o = 0; o < 512; ++o) {
          if (cls[o] == kNoClass) continue;
          const int x = o >> 6, y = (o >> 3) & 7, z = o & 7;
          const std::int64_t gx = bc[0] * 8 + x, gy = bc[1] * 8 + y, gz = bc[2] * 8 + z;
          if (gx == 0 || gy == 0 || gz == 0 || gx == dims[0] - 1 || gy == dims[1] - 1 || gz == dims[2] - 1)
            regions[label[o]].border = 1;
        }
      out.count = count;
      out.local = BlockLabels(label, count);
      out.setFirst(regions[0]);
      if (count > 1) {
        out.rest.reset(new LocalRegion[count - 1]);
        std::copy(regions + 1, regions + count, out.rest.get());
      }
    }
  });
}

// The density x feature-size histogram of the blocks of layers [bz0, bz1).
template <typename TreeT>
void featureHistogram(const BlockTable<TreeT>& table, std::int64_t bz0, std::int64_t bz1, const FeatureSize& fs,
                      const DensityBins<typename TreeT::ValueType>& dbin, std::vector<std::uint64_t>& counts,
                      io::Interrupter* progress) {
  using ValueT = typename TreeT::ValueType;
  const auto& dims = table.dims();
  const auto& nb = table.blocks();
  const auto& options = fs.options();
  const std::int64_t perLayer = nb[0] * nb[1];
  tbb::enumerable_thread_specific<std::vector<std::uint64_t>> local([] { return std::vector<std::uint64_t>(65536, 0); });
  cancellableFor<std::int64_t>(bz0 * perLayer, bz1 * perLayer, 64, progress, [&](const auto& r) {
    auto& h = local.local();
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      const auto bc = table.coords(b);
      int w[3];
      for (int a = 0; a < 3; ++a) w[a] = static_cast<int>(std::min<std::int64_t>(8, dims[a] - bc[a] * 8));
      const auto& e = table.at(b);
      if (!e.leaf && fs.blockIsUniform(b)) {  // a tile or the background: one value, one region
        const int sb = FeatureSize::sizeBin(fs.tag(fs.nodeRegion_[fs.nodeOffset_[b]]), options.minSize, options.maxSize);
        h[static_cast<std::size_t>(sb) * 256 + dbin(e.value)] += static_cast<std::uint64_t>(w[0] * w[1] * w[2]);
        continue;
      }
      for (int x = 0; x < w[0]; ++x)
        for (int y = 0; y < w[1]; ++y)
          for (int z = 0; z < w[2]; ++z) {
            const int o = (x << 6) | (y << 3) | z;
            const std::uint32_t region = fs.nodeRegion_[fs.nodeOf(b, o)];
            const int sb = FeatureSize::sizeBin(fs.tag(region), options.minSize, options.maxSize);
            const ValueT v = e.leaf ? e.leaf->buffer().data()[o] : e.value;
            h[static_cast<std::size_t>(sb) * 256 + dbin(v)]++;
          }
    }
  });
  // Integer sums: the order of the merge cannot change the result.
  for (const auto& h : local)
    for (std::size_t k = 0; k < h.size(); ++k) counts[k] += h[k];
}

// Phase A, chunk by chunk: the regions inside each block (block-local, so no halo).
template <typename GridT>
std::vector<BlockRegions> regionsInBlocks(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                                          const ClassOf<typename GridT::ValueType>& classOf, bool connectivity26,
                                          std::int64_t nBlocks, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  const auto& dims = chunks.header().scan().dims;
  std::vector<BlockRegions> blocks(static_cast<std::size_t>(nBlocks));
  const auto& nb = stats.blocks;
  // Out of core, a window builds only the blocks whose voxels phase A reads: those of two
  // classes and the constant ones (tiles, which cost no leaf); a block of one class whose voxels
  // vary needs only its statistics.
  const auto select = [&](const std::array<std::int64_t, 2>& chunk) {
    BlockSelection only(nb[0], nb[1], chunk[0], chunk[1]);
    for (std::int64_t b = chunk[0] * nb[0] * nb[1]; b < chunk[1] * nb[0] * nb[1]; ++b)
      if (voxelsNeeded(stats, classOf, b)) only.addBlock(b);
    return only;
  };
  forEachSelectedChunkWindow(chunks, plan, progress, select,
                             [&](const auto& chunk, const Volume& window, const BlockSelection* only, io::Interrupter* sub) {
                               // A table of the chunk's layers only (16 bytes a block of them, not of the scan).
                               const BlockTable<TreeT> table(static_cast<const GridT&>(*window.impl().grid).tree(), dims,
                                                             chunk[0], chunk[1]);
                               blockRegions(table, chunk[0], chunk[1], stats, classOf, connectivity26, blocks, only, sub);
                             });
  return blocks;
}

// Every block's first node in the union-find: its regions are nodes nodeOffset_[b] ... Returns
// the number of nodes.
std::uint64_t numberNodes(const std::vector<BlockRegions>& blocks, FeatureSize& fs) {
  fs.nodeOffset_.resize(blocks.size());
  std::uint64_t nodes = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    fs.nodeOffset_[b] = static_cast<std::uint32_t>(nodes);
    nodes += blocks[b].count;
  }
  if (nodes >= 0xFFFFFFFFull) throw std::runtime_error("feature size: too many regions for 32-bit node ids");
  return nodes;
}

// The voxel ranges [lo, hi] of block b's face, edge or corner towards its neighbour b + D
// (extent e voxels inside the scan on each axis).
void faceTowards(const std::array<int, 3>& D, const int (&e)[3], int (&lo)[3], int (&hi)[3]) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = D[a] == 1 ? e[a] - 1 : 0;
    hi[a] = D[a] == -1 ? 0 : e[a] - 1;
  }
}

// Unites the regions of neighbouring voxels of one material class in blocks b and nb; a repeat
// of the last pair of nodes is skipped.
class PairJoiner {
 public:
  PairJoiner(const std::vector<BlockRegions>& blocks, const FeatureSize& fs, UnionFind& uf, std::int64_t b, std::int64_t nb)
      : blocks_(blocks), fs_(fs), uf_(uf), b_(b), nb_(nb) {}
  // Voxel o of b and voxel qo of nb, neighbours.
  void operator()(int o, int qo) {
    if (classAt(b_, o) != classAt(nb_, qo)) return;
    const std::uint32_t na = nodeOf(b_, o), nq = nodeOf(nb_, qo);
    if (na == lastA_ && nq == lastB_) return;
    lastA_ = na;
    lastB_ = nq;
    uf_.unite(na, nq);
  }

 private:
  std::uint32_t nodeOf(std::int64_t b, int o) const {
    return fs_.nodeOffset_[b] + (blocks_[b].local ? blocks_[b].local[o] : 0u);
  }
  std::uint8_t classAt(std::int64_t b, int o) const {
    return blocks_[b].region(blocks_[b].local ? static_cast<int>(blocks_[b].local[o]) : 0).materialClass;
  }
  const std::vector<BlockRegions>& blocks_;
  const FeatureSize& fs_;
  UnionFind& uf_;
  std::int64_t b_, nb_;
  std::uint32_t lastA_ = ~0u, lastB_ = ~0u;
};

// 6-connected, D a face: each voxel of b's face [lo, hi] meets one voxel of the neighbour's.
void joinAcrossFace(PairJoiner& join, const std::array<int, 3>& D, const int (&lo)[3], const int (&hi)[3]) {
  const int axis = D[0] != 0 ? 0 : (D[1] != 0 ? 1 : 2);
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) {
        int q[3] = {x, y, z};
        q[axis] = 0;
        join(leafOffset(x, y, z), leafOffset(q[0], q[1], q[2]));
      }
}

// 26-connected: every voxel of b's face, edge or corner [lo, hi] towards neighbour n = b + D, and
// each of its neighbours (offsets) that lands in n inside the scan.
void joinAcrossOffsets(PairJoiner& join, const std::vector<std::array<int, 3>>& offsets, const std::array<int, 3>& D,
                       const std::int64_t (&n)[3], const std::array<std::int64_t, 3>& dims, const int (&lo)[3],
                       const int (&hi)[3]) {
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) {
        const int o = leafOffset(x, y, z);
        for (const auto& d : offsets) {
          const int q[3] = {x + d[0], y + d[1], z + d[2]};
          bool same = true;  // does q land in block n (and not in b or another block)?
          int local[3];
          for (int a = 0; a < 3; ++a) {
            const int blockStep = q[a] < 0 ? -1 : (q[a] >= kLeafDim ? 1 : 0);
            if (blockStep != D[a]) same = false;
            local[a] = inBlock(q[a]);
          }
          if (!same) continue;
          const std::int64_t g[3] = {n[0] * kLeafDim + local[0], n[1] * kLeafDim + local[1], n[2] * kLeafDim + local[2]};
          if (g[0] >= dims[0] || g[1] >= dims[1] || g[2] >= dims[2]) continue;
          join(o, leafOffset(local[0], local[1], local[2]));
        }
      }
}

// Phase B: joins regions across block faces (and edges and corners when 26-connected), chunk
// faces included. Needs no voxels: only the blocks' regions and local labels.
void joinAcrossBlocks(const BlockGeometry& geometry, const std::vector<BlockRegions>& blocks, const FeatureSize& fs,
                      bool connectivity26, UnionFind& uf, io::Interrupter* progress) {
  static_assert(kLeafLog2 == 3, "the offsets below are those of 8^3 blocks");
  const auto& dims = geometry.dims();
  const std::vector<std::array<int, 3>> blockOffsets = neighbourOffsets(connectivity26, true);
  // Across blocks every offset is needed: a pair of voxels in blocks b and b + D (D forward) may be
  // a backward offset apart, e.g. (-1, +1, 0) between b and b + (0, 1, 0).
  const auto allOffsets = neighbourOffsets(connectivity26, false);
  const std::int64_t nBlocks = static_cast<std::int64_t>(blocks.size());
  cancellableFor<std::int64_t>(0, nBlocks, 64, progress, [&](const auto& r) {
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      const auto bc = geometry.coords(b);
      const int e[3] = {blockExtent(bc[0], dims[0]), blockExtent(bc[1], dims[1]), blockExtent(bc[2], dims[2])};
      for (const auto& D : blockOffsets) {
        const std::int64_t n[3] = {bc[0] + D[0], bc[1] + D[1], bc[2] + D[2]};
        if (!geometry.inside(n[0], n[1], n[2])) continue;
        const std::int64_t nbIndex = geometry.index(n[0], n[1], n[2]);
        if (!blocks[b].local && !blocks[nbIndex].local) {
          if (blocks[b].firstClass == blocks[nbIndex].firstClass)
            uf.unite(fs.nodeOffset_[b], fs.nodeOffset_[nbIndex]);
          continue;
        }
        int lo[3], hi[3];
        faceTowards(D, e, lo, hi);
        PairJoiner join(blocks, fs, uf, b, nbIndex);
        if (connectivity26) joinAcrossOffsets(join, allOffsets, D, n, dims, lo, hi);
        else joinAcrossFace(join, D, lo, hi);
      }
    }
  });
}

// Phase C: numbers the regions by their smallest node and sums their sizes; the blocks' local
// labels move into fs. Every node's parent is itself or a smaller node (unite links under the
// smaller root, path halving only moves a node up its own path), so one ascending pass gives
// every node its root's region without a find() per node: linear, and cache-friendly on huge scans.
void numberRegions(const UnionFind& uf, std::uint64_t nodes, std::vector<BlockRegions>& blocks, FeatureSize& fs) {
  fs.nodeRegion_.resize(static_cast<std::size_t>(nodes));
  std::uint32_t regionCount = 0;
  for (std::uint64_t n = 0; n < nodes; ++n) {
    const std::uint32_t p = uf.parent(static_cast<std::uint32_t>(n));
    assert(p <= n);
    fs.nodeRegion_[n] = p == n ? regionCount++ : fs.nodeRegion_[p];
  }
  fs.regions_.assign(regionCount, Region{});
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& br = blocks[b];
    for (std::uint16_t l = 0; l < br.count; ++l) {
      Region& reg = fs.regions_[fs.nodeRegion_[fs.nodeOffset_[b] + l]];
      const LocalRegion local = br.region(l);
      reg.size += local.size;
      reg.materialClass = local.materialClass;
      reg.touchesBorder = reg.touchesBorder || local.border;
    }
  }
  // Only the blocks of several regions keep labels: 4 bytes a block and 16 a block of several, not
  // 16 a block (128 MB a labelling on an 8 GB scan).
  fs.labelIndex_.assign(blocks.size(), FeatureSize::kUniformBlock);
  fs.mixedLabels_.reserve(static_cast<std::size_t>(
      std::count_if(blocks.begin(), blocks.end(), [](const BlockRegions& br) { return bool(br.local); })));
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (blocks[b].local) {
      fs.labelIndex_[b] = static_cast<std::uint32_t>(fs.mixedLabels_.size());
      fs.mixedLabels_.push_back(std::move(blocks[b].local));
    }
  blocks.clear();
}

// The density x feature-size histogram, chunk by chunk.
template <typename GridT>
void histogramOverChunks(ScanChunks& chunks, const ChunkPlan& plan, FeatureSize& fs, io::Interrupter* progress) {
  using TreeT = typename GridT::TreeType;
  const DensityBins<typename TreeT::ValueType> dbin(chunks.header().info());
  fs.histogram_.assign(65536, 0);
  forEachChunkWindow(chunks, plan, 0, progress, [&](const auto& chunk, const Volume& window, io::Interrupter* sub) {
    const BlockTable<TreeT> table(static_cast<const GridT&>(*window.impl().grid).tree(), fs.dims(), chunk[0], chunk[1]);
    featureHistogram(table, chunk[0], chunk[1], fs, dbin, fs.histogram_, sub);
  });
}

// The phases in order, each with its share of the progress (A 0-30 %, B 30-70 %, the histogram
// 70-100 %); each is cancellable, and a cancel leaves nothing behind (fs is local).
template <typename GridT>
FeatureSize featureSizeTyped(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                             const FeatureSizeOptions& options, io::Interrupter* progress) {
  const VolumeInfo& info = chunks.header().info();
  const std::array<std::int64_t, 3> dims = info.scan.dims;
  const std::array<std::int64_t, 3> nb = {(dims[0] + kLeafDim - 1) / kLeafDim, (dims[1] + kLeafDim - 1) / kLeafDim,
                                          (dims[2] + kLeafDim - 1) / kLeafDim};
  const std::int64_t nBlocks = nb[0] * nb[1] * nb[2];
  if (progress) progress->start("Feature size");
  io::SubProgress phaseA(progress, 0, 30), phaseB(progress, 30, 70), phaseC(progress, 70, 100);
  const ClassOf<typename GridT::ValueType> classOf(options.thresholds, info);
  std::vector<BlockRegions> blocks =
      regionsInBlocks<GridT>(chunks, plan, stats, classOf, options.connectivity26, nBlocks, phaseA.get());

  FeatureSize fs;
  fs.options_ = options;
  fs.dims_ = dims;
  fs.blocks_ = nb;
  const std::uint64_t nodes = numberNodes(blocks, fs);
  UnionFind uf(static_cast<std::size_t>(nodes));
  joinAcrossBlocks(BlockGeometry{dims, nb}, blocks, fs, options.connectivity26, uf, phaseB.get());
  numberRegions(uf, nodes, blocks, fs);
  if (options.histogram) histogramOverChunks<GridT>(chunks, plan, fs, phaseC.get());
  else fs.histogram_.assign(65536, 0);
  if (progress) progress->end();
  return fs;
}

}  // namespace

FeatureSize computeFeatureSize(const Volume& volume, const LeafStats& stats, const FeatureSizeOptions& options,
                               io::Interrupter* progress) {
  if (options.minSize < 1 || options.maxSize < options.minSize)
    throw std::invalid_argument("feature size: need 1 <= min size <= max size");
  const auto chunks = memoryChunks(volume);
  return computeFeatureSize(*chunks, wholeScanPlan(volume.info()), stats, options, progress);
}

FeatureSize computeFeatureSize(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                               const FeatureSizeOptions& options, io::Interrupter* progress) {
  if (options.minSize < 1 || options.maxSize < options.minSize)
    throw std::invalid_argument("feature size: need 1 <= min size <= max size");
  return visitGrid(chunks.header(), [&](const auto& grid) {
    using GridT = std::decay_t<decltype(grid)>;
    return featureSizeTyped<GridT>(chunks, plan, stats, options, progress);
  });
}

}  // namespace ctvdb::sparse
