// A dense table over the scan's 8^3 blocks: for each block, its leaf node or its constant value
// (a tile or the background). Algorithms that walk the scan block by block, and need a block's
// neighbours, use it instead of tree lookups. 16 bytes a block: 128 MB for a 2048^2 x 1000 scan.
#pragma once
#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <vector>

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include "io/scan_info.h"
#include "sparse/leaf_layout.h"

namespace ctvdb::sparse {

template <typename TreeT>
class BlockTable {
 public:
  using LeafT = typename TreeT::LeafNodeType;
  using ValueT = typename TreeT::ValueType;
  static_assert(LeafT::LOG2DIM == kLeafLog2 && LeafT::SIZE == kLeafVoxels, "a block is one 8^3 leaf");
  struct Entry {
    const LeafT* leaf = nullptr;  // null: the whole block holds `value`
    ValueT value{};
  };

  BlockTable(const TreeT& tree, const std::array<std::int64_t, 3>& dims) : dims_(dims) {
    for (int a = 0; a < 3; ++a) blocks_[a] = (dims[a] + 7) / 8;
    entries_.assign(static_cast<std::size_t>(blocks_[0] * blocks_[1] * blocks_[2]), Entry{nullptr, tree.background()});
    // Tiles above leaf level (constant regions of 8^3 and larger).
    auto tile = tree.cbeginValueAll();
    tile.setMaxDepth(TreeT::ValueAllCIter::LEAF_DEPTH - 1);
    for (; tile; ++tile) {
      if (tile.getValue() == tree.background()) continue;
      const openvdb::CoordBBox box = tile.getBoundingBox();
      forBlocksIn(box, [&](Entry& e) { e = Entry{nullptr, tile.getValue()}; });
    }
    std::vector<const LeafT*> leaves;
    leaves.reserve(tree.leafCount());
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) leaves.push_back(leaf.getLeaf());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const openvdb::Coord o = leaves[i]->origin();
        if (!inside(blockOf(o.x()), blockOf(o.y()), blockOf(o.z()))) continue;
        entries_[index(blockOf(o.x()), blockOf(o.y()), blockOf(o.z()))].leaf = leaves[i];
      }
    });
  }

  // Only block layers [bz0, bz1) (clamped to the scan), read by accessor probes: what a pass over
  // a z band needs, at 16 bytes a block of the band instead of the scan. Indices stay the scan's;
  // at() of a block outside the band is an error.
  BlockTable(const TreeT& tree, const std::array<std::int64_t, 3>& dims, std::int64_t bz0, std::int64_t bz1) : dims_(dims) {
    for (int a = 0; a < 3; ++a) blocks_[a] = (dims[a] + 7) / 8;
    bz0 = std::clamp<std::int64_t>(bz0, 0, blocks_[2]);
    bz1 = std::clamp<std::int64_t>(bz1, bz0, blocks_[2]);
    first_ = bz0 * blocks_[0] * blocks_[1];
    entries_.resize(static_cast<std::size_t>((bz1 - bz0) * blocks_[0] * blocks_[1]));
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(bz0 * blocks_[1], bz1 * blocks_[1]), [&](const auto& r) {
      openvdb::tree::ValueAccessor<const TreeT> acc(tree);
      for (std::int64_t row = r.begin(); row != r.end(); ++row) {  // a row of blocks along x
        const std::int64_t by = row % blocks_[1], bz = row / blocks_[1];
        for (std::int64_t bx = 0; bx < blocks_[0]; ++bx) {
          const openvdb::Coord origin(int(bx * 8), int(by * 8), int(bz * 8));
          const LeafT* leaf = acc.probeConstLeaf(origin);
          entries_[index(bx, by, bz) - first_] = Entry{leaf, leaf ? tree.background() : acc.getValue(origin)};
        }
      }
    });
  }

  const std::array<std::int64_t, 3>& blocks() const { return blocks_; }
  const std::array<std::int64_t, 3>& dims() const { return dims_; }
  std::int64_t size() const { return blocks_[0] * blocks_[1] * blocks_[2]; }  // the scan's blocks
  bool inside(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    return bx >= 0 && by >= 0 && bz >= 0 && bx < blocks_[0] && by < blocks_[1] && bz < blocks_[2];
  }
  std::int64_t index(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    assert(inside(bx, by, bz));
    return (bz * blocks_[1] + by) * blocks_[0] + bx;
  }
  const Entry& at(std::int64_t bx, std::int64_t by, std::int64_t bz) const { return at(index(bx, by, bz)); }
  const Entry& at(std::int64_t i) const {
    assert(i >= first_ && i - first_ < static_cast<std::int64_t>(entries_.size()));
    return entries_[static_cast<std::size_t>(i - first_)];
  }
  std::array<std::int64_t, 3> coords(std::int64_t i) const {
    return {i % blocks_[0], (i / blocks_[0]) % blocks_[1], i / (blocks_[0] * blocks_[1])};
  }
  // The i-th block in Z-fastest order: walking blocks this way keeps the previous block, the one
  // whose +Z face a block reads across all of the leaf's cache lines, in cache (leaves are
  // Z-fastest inside too).
  std::array<std::int64_t, 3> coordsZFastest(std::int64_t i) const {
    return {i / (blocks_[2] * blocks_[1]), (i / blocks_[2]) % blocks_[1], i % blocks_[2]};
  }
  // The value of voxel (x, y, z) of a block entry, local coordinates in [0, 8).
  static ValueT voxel(const Entry& e, int x, int y, int z) {
    return e.leaf ? e.leaf->buffer().data()[leafOffset(x, y, z)] : e.value;
  }

 private:
  template <typename F>
  void forBlocksIn(const openvdb::CoordBBox& box, F&& f) {
    const std::int64_t lo[3] = {std::max<std::int64_t>(0, blockOf(box.min().x())), std::max<std::int64_t>(0, blockOf(box.min().y())),
                                std::max<std::int64_t>(0, blockOf(box.min().z()))};
    const std::int64_t hi[3] = {std::min<std::int64_t>(blocks_[0] - 1, blockOf(box.max().x())),
                                std::min<std::int64_t>(blocks_[1] - 1, blockOf(box.max().y())),
                                std::min<std::int64_t>(blocks_[2] - 1, blockOf(box.max().z()))};
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) f(entries_[index(x, y, z) - first_]);
  }

  std::array<std::int64_t, 3> dims_;
  std::array<std::int64_t, 3> blocks_;
  std::vector<Entry> entries_;
  std::int64_t first_ = 0;  // the scan's index of entries_[0]
};

}  // namespace ctvdb::sparse
