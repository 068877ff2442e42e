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

// Adds the voxels of the box [lo, hi] (inclusive, within the scan) block by block, but those of
// block `own` (whose range the statistics hold): a leaf's from its buffer (z innermost, where its
// values lie side by side), a leafless block's one value.
template <typename TreeT>
void addBox(const sparse::BlockTable<TreeT>& table, const std::int64_t (&lo)[3], const std::int64_t (&hi)[3],
            std::int64_t own, StoredRange<typename TreeT::ValueType>& range) {
  for (std::int64_t bz = lo[2] >> kLeafLog2; bz <= hi[2] >> kLeafLog2; ++bz)
    for (std::int64_t by = lo[1] >> kLeafLog2; by <= hi[1] >> kLeafLog2; ++by)
      for (std::int64_t bx = lo[0] >> kLeafLog2; bx <= hi[0] >> kLeafLog2; ++bx) {
        const std::int64_t i = table.index(bx, by, bz);
        if (i == own) continue;
        const auto& e = table.at(i);
        if (!e.leaf) {
          range.add(e.value);
          continue;
        }
        const std::int64_t b[3] = {bx, by, bz};
        int from[3], to[3];  // the box within the block, local coordinates
        for (int a = 0; a < 3; ++a) {
          const std::int64_t origin = b[a] << kLeafLog2;
          from[a] = static_cast<int>(std::max(lo[a], origin) - origin);
          to[a] = static_cast<int>(std::min(hi[a], origin + kLeafMask) - origin);
        }
        const auto* v = e.leaf->buffer().data();
        for (int x = from[0]; x <= to[0]; ++x)
          for (int y = from[1]; y <= to[1]; ++y)
            for (int z = from[2]; z <= to[2]; ++z) range.add(v[sparse::leafOffset(x, y, z)]);
      }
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

// Each leaf b's range over voxels 8b - below .. 8b + 7 + above per axis, clamped to the scan.
// The samples' support (0, 1) of a leaf inside the scan reads its neighbours' faces directly.
template <typename GridT>
void supportTyped(const GridT& grid, const sparse::VolumeInfo& info, int below, int above, BlockRanges& r) {
  using TreeT = typename GridT::TreeType;
  const auto& dims = info.scan.dims;
  const std::int64_t blocks[3] = {leavesFor(dims[0]), leavesFor(dims[1]), leavesFor(dims[2])};
  for (std::int64_t bz0 = 0; bz0 < blocks[2]; bz0 += kBandLayers) {
    const std::int64_t bz1 = std::min(blocks[2], bz0 + kBandLayers);
    const sparse::BlockTable<TreeT> table(grid.tree(), dims, bz0 - 1, bz1 + 1);  // with the layers beside
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(bz0 * blocks[1], bz1 * blocks[1]), [&](const auto& rows) {
      for (std::int64_t row = rows.begin(); row != rows.end(); ++row) {
        for (std::int64_t bx = 0; bx < blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, row % blocks[1], row / blocks[1]};
          const std::int64_t i = table.index(b[0], b[1], b[2]);
          StoredRange<typename TreeT::ValueType> beside;
          std::int64_t lo[3], hi[3];
          bool inside = below == 0 && above == 1;
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::max<std::int64_t>((b[a] << kLeafLog2) - below, 0);
            hi[a] = std::min<std::int64_t>((b[a] << kLeafLog2) + kLeafMask + above, dims[a] - 1);
            inside = inside && hi[a] == (b[a] << kLeafLog2) + kLeafVoxels;
          }
          if (inside) addUpperLayerInside(table, b, beside);
          else addBox(table, lo, hi, i, beside);
          if (beside.empty()) continue;
          r.lo[i] = std::min(r.lo[i], static_cast<float>(info.toValue(double(beside.lo))));
          r.hi[i] = std::max(r.hi[i], static_cast<float>(info.toValue(double(beside.hi))));
        }
      }
    });
  }
}

BlockRanges supportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats, int below, int above) {
  BlockRanges r{stats.minValue, stats.maxValue};
  sparse::visitGrid(volume, [&](const auto& grid) { supportTyped(grid, volume.info(), below, above, r); });
  return r;
}

}  // namespace

BlockRanges sampleSupportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats) {
  return supportRanges(volume, stats, 0, 1);
}

BlockRanges segmentSupportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats) {
  return supportRanges(volume, stats, 1, 2);
}

}  // namespace ctvdb::gpu
