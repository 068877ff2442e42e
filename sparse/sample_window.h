// A dense copy of the 3x3x3 blocks around one 8^3 block (24^3 voxels, indices clamped to the
// scan), so that traces starting in the block sample without block-table lookups. Samples give
// exactly what TrilinearSampler gives; positions whose 4x4x4 neighbourhood leaves the window
// report false and the caller falls back to the TrilinearSampler.
//
// The window is three columns of 3x3 blocks along x. A gather keeps the columns it already holds
// for the same (by, bz): blocks are traced in x order, so the gather for the next block of a row
// copies one column of 9 blocks, not 27. A window serves one block table.
#pragma once
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sparse/block_table.h"
#include "sparse/trilinear_sampler.h"

namespace ctvdb::sparse {

template <typename TreeT>
class SampleWindow {
 public:
  static constexpr int kSide = 3 * kLeafDim;  // a block and its neighbours on each side
  using Table = BlockTable<TreeT>;

  SampleWindow() : v_(static_cast<std::size_t>(kSide) * kSide * kSide) {}

  // Fills the window for block (bx, by, bz): global indices 8b-8 .. 8b+15 on each axis.
  void gather(const Table& table, std::int64_t bx, std::int64_t by, std::int64_t bz) {
    assert(table_ == nullptr || table_ == &table);  // the columns kept are this table's
    table_ = &table;
    const std::int64_t b[3] = {bx, by, bz};
    for (int a = 0; a < 3; ++a) lo_[a] = b[a] * kLeafDim - kLeafDim;
    if (by != by_ || bz != bz_) {
      std::fill(std::begin(column_), std::end(column_), kNoColumn);
      by_ = by;
      bz_ = bz;
    }
    for (int c = 0; c < 3; ++c) {
      const std::int64_t cx = bx - 1 + c;
      const int slot = slotOf(cx);
      if (column_[slot] != cx) fillColumn(table, cx, slot);
      column_[slot] = cx;
      for (int x = 0; x < kLeafDim; ++x) rowX_[c * kLeafDim + x] = (slot * kLeafDim + x) * kSide * kSide;
    }
  }

  // The sample at index-space position (x, y, z) within the scan, if the window holds its voxels.
  bool sample(double x, double y, double z, const GradientScale& scale, TrilinearSample* out) const {
    const double p[3] = {x, y, z};
    int base[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      // floor(p), exactly (p is within the scan, far inside int64), in fewer steps than std::floor's.
      std::int64_t i = static_cast<std::int64_t>(p[a]);
      i -= static_cast<double>(i) > p[a];
      const std::int64_t w = i - lo_[a] - 1;
      if (w < 0 || w + 4 > kSide) return false;
      base[a] = static_cast<int>(w);
      f[a] = p[a] - static_cast<double>(i);
    }
    const double* o = v_.data() + base[2] * kSide + base[1];
    const int* rowX = rowX_ + base[0];
    *out = trilinearFromRows([o, rowX](int i, int k) { return o + rowX[i] + k * kSide; }, f, scale);
    return true;
  }

  // What the vector lanes (sparse/lh_lanes_avx2.h) read as sample() does: the voxels, the
  // window's first index per axis, and the offset of each x row (0 .. kSide - 1) in the voxels.
  const double* voxels() const { return v_.data(); }
  const std::int64_t* low() const { return lo_; }
  const int* rowOffsets() const { return rowX_; }

 private:
  static constexpr std::int64_t kNoColumn = INT64_MIN;
  static int slotOf(std::int64_t cx) { return static_cast<int>(((cx % 3) + 3) % 3); }
  // Slot s's voxel (x, y, z), y fastest: the rows along y that trilinearFromRows reads lie side by side.
  double* at(int slot, int x, int y, int z) { return &v_[((slot * kLeafDim + x) * kSide + z) * kSide + y]; }

  // Column cx (the 3x3 blocks at x block cx) into slot `slot`.
  void fillColumn(const Table& table, std::int64_t cx, int slot) {
    const auto& dims = table.dims();
    const bool interior = cx >= 0 && (cx + 1) * kLeafDim <= dims[0] && lo_[1] >= 0 && lo_[1] + kSide <= dims[1] &&
                          lo_[2] >= 0 && lo_[2] + kSide <= dims[2];
    if (interior)
      fillInteriorColumn(table, cx, slot);
    else
      fillBorderColumn(table, cx, slot);
  }

  // Whole blocks: a leaf's rows along z, transposed into rows along y.
  void fillInteriorColumn(const Table& table, std::int64_t cx, int slot) {
    for (int cy = 0; cy < 3; ++cy)
      for (int cz = 0; cz < 3; ++cz) {
        const auto& e = table.at(cx, by_ - 1 + cy, bz_ - 1 + cz);
        if (!e.leaf) {
          for (int x = 0; x < kLeafDim; ++x)
            for (int z = 0; z < kLeafDim; ++z) {
              double* dst = at(slot, x, cy * kLeafDim, cz * kLeafDim + z);
              std::fill(dst, dst + kLeafDim, static_cast<double>(e.value));
            }
          continue;
        }
        const auto* data = e.leaf->buffer().data();
        for (int x = 0; x < kLeafDim; ++x)
          for (int y = 0; y < kLeafDim; ++y) {
            const auto* src = data + leafOffset(x, y, 0);
            double* dst = at(slot, x, cy * kLeafDim + y, cz * kLeafDim);
            for (int z = 0; z < kLeafDim; ++z) dst[z * kSide] = static_cast<double>(src[z]);
          }
      }
  }

  // At the scan's border: voxel by voxel, indices clamped.
  void fillBorderColumn(const Table& table, std::int64_t cx, int slot) {
    const auto& dims = table.dims();
    auto clamp = [&](std::int64_t g, int a) { return std::clamp<std::int64_t>(g, 0, dims[a] - 1); };
    for (int x = 0; x < kLeafDim; ++x) {
      const std::int64_t gx = clamp(cx * kLeafDim + x, 0);
      for (int z = 0; z < kSide; ++z) {
        const std::int64_t gz = clamp(lo_[2] + z, 2);
        double* dst = at(slot, x, 0, z);
        for (int y = 0; y < kSide; ++y) {
          const std::int64_t gy = clamp(lo_[1] + y, 1);
          const auto& e = table.at(blockOf(gx), blockOf(gy), blockOf(gz));
          dst[y] = static_cast<double>(Table::voxel(e, inBlock(gx), inBlock(gy), inBlock(gz)));
        }
      }
    }
  }

  std::vector<double> v_;  // exact for uint8, uint16 and float storage; doubles: the sample reads no conversion
  const Table* table_ = nullptr;
  std::int64_t lo_[3] = {0, 0, 0};
  std::int64_t by_ = kNoColumn, bz_ = kNoColumn;
  std::int64_t column_[3] = {kNoColumn, kNoColumn, kNoColumn};  // the x block each slot holds
  int rowX_[kSide] = {};  // the offset of the window's x row (0 .. 23, from lo_[0]) in v_
};

}  // namespace ctvdb::sparse
