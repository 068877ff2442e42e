// Trilinear sampling of a Volume for the CPU reference raycaster, through a dense BlockTable (no
// tree accessors per sample). Positions are in index space and may lie anywhere in the volume's
// box (voxel centres +- half a voxel): voxel indices are clamped to the scan, so a sample is what
// a GL_LINEAR 3D texture lookup with CLAMP_TO_EDGE gives. Values are as read (stored - offset).
// Includes OpenVDB (via sparse/block_table.h): include it from .cpp files only.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "sparse/block_table.h"
#include "sparse/trilinear_sampler.h"

namespace ctvdb::gpu {

template <typename TreeT>
class VolumeSampler {
 public:
  using Table = sparse::BlockTable<TreeT>;
  using ValueT = typename TreeT::ValueType;
  static_assert(TreeT::LeafNodeType::LOG2DIM == 3, "g >> 3, g & 7 below: the 8^3 leaves of gpu/leaf_size.h");

  VolumeSampler(const Table& table, const std::array<double, 3>& spacing, double offset, double scale = 1.0)
      : table_(table), full_(table, sparse::GradientScale(spacing)), offset_(offset), scale_(scale) {
    for (int a = 0; a < 3; ++a) {
      dims_[a] = table.dims()[a];
      hi_[a] = static_cast<double>(dims_[a]);
    }
  }

  // The trilinear value (as read) at index-space position q.
  double value(const std::array<double, 3>& q) const {
    std::int64_t block[3][2];
    int local[3][2];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const double p = std::clamp(q[a], -1.0, hi_[a]);
      const double fl = std::floor(p);
      f[a] = p - fl;
      const std::int64_t base = static_cast<std::int64_t>(fl);
      for (int i = 0; i < 2; ++i) {
        const std::int64_t g = std::clamp<std::int64_t>(base + i, 0, dims_[a] - 1);
        block[a][i] = g >> 3;
        local[a][i] = static_cast<int>(g & 7);
      }
    }
    double v[2][2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
          const auto& e = table_.at(block[0][i], block[1][j], block[2][k]);
          v[i][j][k] = static_cast<double>(Table::voxel(e, local[0][i], local[1][j], local[2][k]));
        }
    // z first, then y, then x (the order trilinearFromRows uses).
    const double wz0 = 1.0 - f[2], wz1 = f[2], wy0 = 1.0 - f[1], wy1 = f[1], wx0 = 1.0 - f[0], wx1 = f[0];
    double zr[2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) zr[i][j] = wz0 * v[i][j][0] + wz1 * v[i][j][1];
    const double s = wx0 * (wy0 * zr[0][0] + wy1 * zr[0][1]) + wx1 * (wy0 * zr[1][0] + wy1 * zr[1][1]);
    return (s - offset_) * scale_;
  }

  // Value (as read) and gradient (world units: central differences of trilinear samples one voxel
  // either side, over twice the spacing) at index-space position q.
  sparse::TrilinearSample sample(const std::array<double, 3>& q) const {
    sparse::TrilinearSample s =
        full_.sample(std::clamp(q[0], -1.0, hi_[0]), std::clamp(q[1], -1.0, hi_[1]), std::clamp(q[2], -1.0, hi_[2]));
    s.value = (s.value - offset_) * scale_;
    for (auto& g : s.gradient) g *= scale_;
    s.magnitude2 *= scale_ * scale_;
    return s;
  }

 private:
  const Table& table_;
  sparse::TrilinearSampler<TreeT> full_;
  double offset_, scale_;
  std::int64_t dims_[3];
  double hi_[3];
};

}  // namespace ctvdb::gpu
