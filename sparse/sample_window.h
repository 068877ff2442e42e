// A dense copy of the 3x3x3 blocks around one 8^3 block (24^3 voxels, indices clamped to the
// scan), so that traces starting in the block sample without block-table lookups. Samples give
// exactly what TrilinearSampler gives; positions whose 4x4x4 neighbourhood leaves the window
// report false and the caller falls back to the TrilinearSampler.
#pragma once
#include <algorithm>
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
    const std::int64_t b[3] = {bx, by, bz};
    const auto& dims = table.dims();
    bool interior = true;
    for (int a = 0; a < 3; ++a) {
      lo_[a] = b[a] * 8 - 8;
      interior = interior && lo_[a] >= 0 && lo_[a] + kSide <= dims[a];
    }
    if (interior) {
      // Whole blocks: 27 copies of 8x8 rows of 8.
      for (int cx = 0; cx < 3; ++cx)
        for (int cy = 0; cy < 3; ++cy)
          for (int cz = 0; cz < 3; ++cz) {
            const auto& e = table.at(bx - 1 + cx, by - 1 + cy, bz - 1 + cz);
            for (int x = 0; x < 8; ++x)
              for (int y = 0; y < 8; ++y) {
                float* dst = &v_[at(cx * 8 + x, cy * 8 + y, cz * 8)];
                if (e.leaf) {
                  const auto* src = e.leaf->buffer().data() + leafOffset(x, y, 0);
                  for (int z = 0; z < 8; ++z) dst[z] = static_cast<float>(src[z]);
                } else {
                  std::fill(dst, dst + 8, static_cast<float>(e.value));
                }
              }
          }
      return;
    }
    // At the scan's border: voxel by voxel, indices clamped.
    for (int x = 0; x < kSide; ++x) {
      const std::int64_t gx = std::clamp<std::int64_t>(lo_[0] + x, 0, dims[0] - 1);
      for (int y = 0; y < kSide; ++y) {
        const std::int64_t gy = std::clamp<std::int64_t>(lo_[1] + y, 0, dims[1] - 1);
        for (int z = 0; z < kSide; ++z) {
          const std::int64_t gz = std::clamp<std::int64_t>(lo_[2] + z, 0, dims[2] - 1);
          const auto& e = table.at(blockOf(gx), blockOf(gy), blockOf(gz));
          v_[at(x, y, z)] = static_cast<float>(Table::voxel(e, inBlock(gx), inBlock(gy), inBlock(gz)));
        }
      }
    }
  }

  // The sample at index-space position (x, y, z) within the scan, if the window holds its voxels.
  bool sample(double x, double y, double z, const GradientScale& scale, TrilinearSample* out) const {
    const double p[3] = {x, y, z};
    int base[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const double fl = std::floor(p[a]);
      const std::int64_t w = static_cast<std::int64_t>(fl) - lo_[a] - 1;
      if (w < 0 || w + 4 > kSide) return false;
      base[a] = static_cast<int>(w);
      f[a] = p[a] - fl;
    }
    const float* o = &v_[at(base[0], base[1], base[2])];
    *out = trilinearFromCube([o](int i, int j, int k) { return static_cast<double>(o[(i * kSide + j) * kSide + k]); }, f, scale);
    return true;
  }

 private:
  static int at(int x, int y, int z) { return (x * kSide + y) * kSide + z; }
  std::vector<float> v_;  // exact for uint8, uint16 and float storage
  std::int64_t lo_[3] = {0, 0, 0};
};

}  // namespace ctvdb::sparse
