#include "gpu/sample_support.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <limits>

#include "gpu/leaf_size.h"
#include "sparse/block_table.h"
#include "sparse/leaf_layout.h"
#include "sparse/volume_grid.h"

namespace ctvdb::gpu {
namespace {

// Block layers along z read at a time: the band's block table (16 bytes a block) stays small.
constexpr std::int64_t kBandLayers = 16;

// The running min and max of stored values.
template <typename ValueT>
struct StoredRange {
  ValueT lo = std::numeric_limits<ValueT>::max(), hi = std::numeric_limits<ValueT>::lowest();
  void add(ValueT v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return hi < lo; }
};

// Adds the voxels of leaf b's upper layer: x, y or z one past the leaf, the others in
// [8b, 8b + 8], all within the scan. The +x face takes the edges and the corner.
template <typename TreeT>
void addUpperLayer(const sparse::BlockTable<TreeT>& table, const std::int64_t b[3],
                   StoredRange<typename TreeT::ValueType>& range) {
  const auto& dims = table.dims();
  std::int64_t lo[3], last[3], past[3];  // the leaf's first voxel, its last within the scan, one past the leaf
  for (int a = 0; a < 3; ++a) {
    lo[a] = b[a] << kLeafLog2;
    last[a] = std::min(lo[a] + kLeafMask, dims[a] - 1);
    past[a] = lo[a] + kLeafVoxels;
  }
  const auto voxel = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto& e = table.at(x >> kLeafLog2, y >> kLeafLog2, z >> kLeafLog2);
    return sparse::BlockTable<TreeT>::voxel(e, int(x & kLeafMask), int(y & kLeafMask), int(z & kLeafMask));
  };
  const std::int64_t yEnd = past[1] < dims[1] ? past[1] : last[1];
  const std::int64_t zEnd = past[2] < dims[2] ? past[2] : last[2];
  if (past[0] < dims[0])
    for (std::int64_t z = lo[2]; z <= zEnd; ++z)
      for (std::int64_t y = lo[1]; y <= yEnd; ++y) range.add(voxel(past[0], y, z));
  if (past[1] < dims[1])
    for (std::int64_t z = lo[2]; z <= zEnd; ++z)
      for (std::int64_t x = lo[0]; x <= last[0]; ++x) range.add(voxel(x, past[1], z));
  if (past[2] < dims[2])
    for (std::int64_t y = lo[1]; y <= last[1]; ++y)
      for (std::int64_t x = lo[0]; x <= last[0]; ++x) range.add(voxel(x, y, past[2]));
}

// The same for a leaf whose upper layer lies inside the scan (8b + 8 < dims on every axis),
// read from the neighbours' buffers: the +x, +y and +z faces (64 voxels each, at local 0 along
// their axis), the three edges (8 each) and the corner. A neighbour without a leaf is one value.
template <typename TreeT>
void addUpperLayerInside(const sparse::BlockTable<TreeT>& table, const std::int64_t b[3],
                         StoredRange<typename TreeT::ValueType>& range) {
  using Entry = typename sparse::BlockTable<TreeT>::Entry;
  // Voxels offset(i, j) of the entry for i, j in [0, n).
  const auto add = [&](const Entry& e, int ni, int nj, auto offset) {
    if (!e.leaf) {
      range.add(e.value);
      return;
    }
    const auto* v = e.leaf->buffer().data();
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j) range.add(v[offset(i, j)]);
  };
  const std::int64_t x = b[0], y = b[1], z = b[2];
  add(table.at(x + 1, y, z), 8, 8, [](int i, int j) { return sparse::leafOffset(0, i, j); });
  add(table.at(x, y + 1, z), 8, 8, [](int i, int j) { return sparse::leafOffset(i, 0, j); });
  add(table.at(x, y, z + 1), 8, 8, [](int i, int j) { return sparse::leafOffset(i, j, 0); });
  add(table.at(x + 1, y + 1, z), 1, 8, [](int, int j) { return sparse::leafOffset(0, 0, j); });
  add(table.at(x + 1, y, z + 1), 1, 8, [](int, int j) { return sparse::leafOffset(0, j, 0); });
  add(table.at(x, y + 1, z + 1), 1, 8, [](int, int j) { return sparse::leafOffset(j, 0, 0); });
  add(table.at(x + 1, y + 1, z + 1), 1, 1, [](int, int) { return 0; });
}

template <typename GridT>
void supportTyped(const GridT& grid, const sparse::VolumeInfo& info, BlockRanges& r) {
  using TreeT = typename GridT::TreeType;
  const auto& dims = info.scan.dims;
  const std::int64_t blocks[3] = {leavesFor(dims[0]), leavesFor(dims[1]), leavesFor(dims[2])};
  for (std::int64_t bz0 = 0; bz0 < blocks[2]; bz0 += kBandLayers) {
    const std::int64_t bz1 = std::min(blocks[2], bz0 + kBandLayers);
    const sparse::BlockTable<TreeT> table(grid.tree(), dims, bz0, bz1 + 1);  // with the layer above
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(bz0 * blocks[1], bz1 * blocks[1]), [&](const auto& rows) {
      for (std::int64_t row = rows.begin(); row != rows.end(); ++row) {
        for (std::int64_t bx = 0; bx < blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, row % blocks[1], row / blocks[1]};
          StoredRange<typename TreeT::ValueType> layer;
          const bool inside = ((b[0] + 1) << kLeafLog2) < dims[0] && ((b[1] + 1) << kLeafLog2) < dims[1] &&
                              ((b[2] + 1) << kLeafLog2) < dims[2];
          if (inside) addUpperLayerInside(table, b, layer);
          else addUpperLayer(table, b, layer);
          if (layer.empty()) continue;
          const std::size_t i = static_cast<std::size_t>(table.index(b[0], b[1], b[2]));
          r.lo[i] = std::min(r.lo[i], static_cast<float>(info.toValue(double(layer.lo))));
          r.hi[i] = std::max(r.hi[i], static_cast<float>(info.toValue(double(layer.hi))));
        }
      }
    });
  }
}

}  // namespace

BlockRanges sampleSupportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats) {
  BlockRanges r{stats.minValue, stats.maxValue};
  sparse::visitGrid(volume, [&](const auto& grid) { supportTyped(grid, volume.info(), r); });
  return r;
}

}  // namespace ctvdb::gpu
