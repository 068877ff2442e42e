// Shared by the block-culling tests: a dense copy of a small random scan (values, central-difference
// gradients, trilinear samples), random scans of constant / noisy / air blocks, random small 2D
// widgets, and GL_LINEAR lookups of 1D and 2D opacity tables, for brute force over the voxels.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "io/scan_info.h"
#include "io/transfer_function_2d.h"

namespace ctvdb::culling_test {

struct Dense {
  io::ScanInfo info;
  std::vector<std::uint16_t> v;
  double at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    x = std::clamp<std::int64_t>(x, 0, info.dims[0] - 1);
    y = std::clamp<std::int64_t>(y, 0, info.dims[1] - 1);
    z = std::clamp<std::int64_t>(z, 0, info.dims[2] - 1);
    return v[static_cast<std::size_t>((z * info.dims[1] + y) * info.dims[0] + x)];
  }
  // Central differences, clamped at the border, spacing 1 (sparse/histogram.h's definition).
  std::array<double, 3> gradient(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return {(at(x + 1, y, z) - at(x - 1, y, z)) / 2, (at(x, y + 1, z) - at(x, y - 1, z)) / 2,
            (at(x, y, z + 1) - at(x, y, z - 1)) / 2};
  }
  // Trilinear value and the trilinear blend of the voxel gradients (what central differences of
  // trilinear samples one voxel apart give) at p.
  void sample(const double p[3], double* value, double* gm) const {
    std::int64_t b[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      b[a] = static_cast<std::int64_t>(std::floor(p[a]));
      f[a] = p[a] - b[a];
    }
    double s = 0, g[3] = {0, 0, 0};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
          const double w = (i ? f[0] : 1 - f[0]) * (j ? f[1] : 1 - f[1]) * (k ? f[2] : 1 - f[2]);
          s += w * at(b[0] + i, b[1] + j, b[2] + k);
          const auto gv = gradient(b[0] + i, b[1] + j, b[2] + k);
          for (int a = 0; a < 3; ++a) g[a] += w * gv[a];
        }
    *value = s;
    *gm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  }
};

// air: whether some blocks are all 0 (else every block is a constant or noisy level).
inline Dense randomScan(std::mt19937& rng, std::array<std::int64_t, 3> dims, bool air = true) {
  Dense d;
  d.info.dims = dims;
  d.info.type = io::VoxelType::UInt16;
  std::uniform_int_distribution<int> kind(air ? 0 : 1, 3), level(0, 1000), noise(-60, 60);
  std::vector<int> blockKind, blockLevel;
  const std::int64_t nb = ((dims[0] + 7) / 8) * ((dims[1] + 7) / 8) * ((dims[2] + 7) / 8);
  for (std::int64_t i = 0; i < nb; ++i) {
    blockKind.push_back(kind(rng));
    blockLevel.push_back(level(rng));
  }
  d.v.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) {
        const std::int64_t b = ((z / 8) * ((dims[1] + 7) / 8) + y / 8) * ((dims[0] + 7) / 8) + x / 8;
        int value = 0;
        if (blockKind[b] == 1) value = blockLevel[b];
        else if (blockKind[b] >= 2) value = std::clamp(blockLevel[b] + noise(rng), 0, 1000);
        d.v[i++] = static_cast<std::uint16_t>(value);
      }
  return d;
}

// A few small widgets of every kind, so that most of the LUT is transparent.
inline io::TransferFunction2D randomTf(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  io::TransferFunction2D tf;
  const int n = 1 + static_cast<int>(u(rng) * 4);
  for (int i = 0; i < n; ++i) {
    const double w = 1 + 20 * u(rng), h = 1 + 60 * u(rng);
    io::Widget wd = io::Widget::make(static_cast<io::WidgetKind>(static_cast<int>(u(rng) * 4) % 4), 256 * u(rng) - w / 2,
                                     256 * u(rng) - h / 2, w, h, {1, 1, 1, 0.2 + 0.8 * u(rng)});
    if (wd.kind == io::WidgetKind::Free) wd.rgba[1][3] = wd.rgba[2][3] = 0;  // alpha only on the left
    tf.widgets.push_back(wd);
  }
  return tf;
}

// A GL_LINEAR lookup of the 256 x 256 alpha with texel centres at the bin centres.
inline double lutAlpha(const std::vector<float>& alpha, double s, double t) {
  const double x = std::clamp(s, 0.0, 1.0) * 256 - 0.5, y = std::clamp(t, 0.0, 1.0) * 256 - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto a = [&](int i, int j) {
    i = std::clamp(i, 0, 255);
    j = std::clamp(j, 0, 255);
    return static_cast<double>(alpha[static_cast<std::size_t>(j) * 256 + i]);
  };
  return (1 - fy) * ((1 - fx) * a(x0, y0) + fx * a(x0 + 1, y0)) + fy * ((1 - fx) * a(x0, y0 + 1) + fx * a(x0 + 1, y0 + 1));
}


// A GL_LINEAR lookup of a 1D table of n entries, entry i at t = i / (n - 1).
inline double lutAlpha1d(const std::vector<float>& alpha, double t) {
  const int n = static_cast<int>(alpha.size());
  const double x = std::clamp(t, 0.0, 1.0) * (n - 1);
  const int i0 = std::min(static_cast<int>(std::floor(x)), n - 2);
  const double w = x - i0;
  return (1 - w) * alpha[i0] + w * alpha[i0 + 1];
}

}  // namespace ctvdb::culling_test
