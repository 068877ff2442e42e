#include "gpu/block_culling_2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sparse/histogram.h"

namespace ctvdb::gpu {
namespace {

// Per block, the min of `lo` and the max of `hi` over the block and its 26 neighbours (clamped at
// the scan's border), separably along each axis.
void dilate(const sparse::LeafStats& stats, std::vector<float>* lo, std::vector<float>* hi) {
  const auto& n = stats.blocks;
  std::vector<float> tlo(lo->size()), thi(hi->size());
  const std::int64_t stride[3] = {1, n[0], n[0] * n[1]};
  for (int a = 0; a < 3; ++a) {
    for (std::int64_t bz = 0; bz < n[2]; ++bz)
      for (std::int64_t by = 0; by < n[1]; ++by)
        for (std::int64_t bx = 0; bx < n[0]; ++bx) {
          const std::int64_t c[3] = {bx, by, bz};
          const std::int64_t i = stats.index(bx, by, bz);
          float l = (*lo)[i], h = (*hi)[i];
          if (c[a] > 0) {
            l = std::min(l, (*lo)[i - stride[a]]);
            h = std::max(h, (*hi)[i - stride[a]]);
          }
          if (c[a] + 1 < n[a]) {
            l = std::min(l, (*lo)[i + stride[a]]);
            h = std::max(h, (*hi)[i + stride[a]]);
          }
          tlo[i] = l;
          thi[i] = h;
        }
    lo->swap(tlo);
    hi->swap(thi);
  }
}

}  // namespace

OpacitySat2D::OpacitySat2D(const std::vector<float>& alpha, int width, int height)
    : width_(width), height_(height) {
  if (width < 1 || height < 1 || alpha.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("OpacitySat2D: alpha must hold width * height entries");
  sum_.assign(static_cast<std::size_t>(width + 1) * (height + 1), 0);
  for (int y = 0; y < height; ++y) {
    std::uint32_t row = 0;
    for (int x = 0; x < width; ++x) {
      row += alpha[static_cast<std::size_t>(y) * width + x] > 0.0f ? 1u : 0u;
      sum_[static_cast<std::size_t>(y + 1) * (width + 1) + x + 1] = f(x + 1, y) + row;
    }
  }
}

std::uint32_t OpacitySat2D::count(int x0, int x1, int y0, int y1) const {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::clamp(x0, 0, width_ - 1);
  x1 = std::clamp(x1, 0, width_ - 1);
  y0 = std::clamp(y0, 0, height_ - 1);
  y1 = std::clamp(y1, 0, height_ - 1);
  // f(max, max) - f(min, max) - f(max, min) + f(min, min), with exclusive lower corners.
  return f(x1 + 1, y1 + 1) - f(x0, y1 + 1) - f(x1 + 1, y0) + f(x0, y0);
}

bool OpacitySat2D::anyVisible(int x0, int x1, int y0, int y1) const { return count(x0, x1, y0, y1) > 0; }

std::vector<std::uint8_t> activeBlocksGm(const sparse::LeafStats& stats, const OpacitySat2D& sat, double vmin,
                                         double vmax) {
  std::vector<float> lo = stats.minValue, hi = stats.maxValue;
  dilate(stats, &lo, &hi);
  std::vector<float> gZero(stats.maxGradient.size(), 0.0f), gHi = stats.maxGradient;
  dilate(stats, &gZero, &gHi);
  std::vector<std::uint8_t> active(lo.size(), 0);
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < lo.size(); ++i) {
    // The stats are rounded to float: step one float outwards so that the true range is inside.
    const int x0 = sparse::densityBin(std::nextafter(lo[i], -inf), vmin, vmax) - 1;
    const int x1 = sparse::densityBin(std::nextafter(hi[i], inf), vmin, vmax) + 1;
    const int y1 = sparse::gradientBin(std::nextafter(gHi[i], inf), stats.gradientMax) + 1;
    active[i] = sat.anyVisible(x0, x1, 0, y1) ? 1 : 0;
  }
  return active;
}

}  // namespace ctvdb::gpu
