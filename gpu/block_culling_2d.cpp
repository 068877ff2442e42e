#include "gpu/block_culling_2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gpu/block_culling.h"
#include "sparse/histogram.h"

namespace ctvdb::gpu {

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
  std::vector<float> gZero(stats.maxGradient.size(), 0.0f), gHi = stats.maxGradient;
  dilateOverNeighbours(stats, &gZero, &gHi);
  return activeBlocksGm(stats, neighbourhoodRanges(stats), gHi, sat, vmin, vmax);
}

std::vector<std::uint8_t> activeBlocksGm(const sparse::LeafStats& stats, const BlockRanges& density,
                                         const std::vector<float>& gHi, const OpacitySat2D& sat, double vmin,
                                         double vmax) {
  const auto& lo = density.lo;
  const auto& hi = density.hi;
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
