#include "bench/dense_histogram.h"

#include <algorithm>
#include <cmath>

namespace ctvdb::bench {

DenseHistogram denseHistogram2D(const std::vector<float>& v, const std::array<std::int64_t, 3>& n,
                                const std::array<double, 3>& s, double vmin, double vmax) {
  auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    x = std::clamp<std::int64_t>(x, 0, n[0] - 1);
    y = std::clamp<std::int64_t>(y, 0, n[1] - 1);
    z = std::clamp<std::int64_t>(z, 0, n[2] - 1);
    return static_cast<double>(v[static_cast<std::size_t>((z * n[1] + y) * n[0] + x)]);
  };
  auto gradient = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double gx = (at(x + 1, y, z) - at(x - 1, y, z)) / (2 * s[0]);
    const double gy = (at(x, y + 1, z) - at(x, y - 1, z)) / (2 * s[1]);
    const double gz = (at(x, y, z + 1) - at(x, y, z - 1)) / (2 * s[2]);
    return std::sqrt(gx * gx + gy * gy + gz * gz);
  };
  DenseHistogram h;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) h.gradientMax = std::max(h.gradientMax, gradient(x, y, z));
  h.counts.assign(256 * 256, 0);
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) {
        const double d = vmax > vmin ? std::floor((at(x, y, z) - vmin) * 256 / (vmax - vmin)) : 0.0;
        const double g = h.gradientMax > 0 ? std::floor(gradient(x, y, z) * 256 / h.gradientMax) : 0.0;
        h.counts[static_cast<std::size_t>(std::min(255.0, g)) * 256 + static_cast<std::size_t>(std::min(255.0, d))]++;
      }
  return h;
}

}  // namespace ctvdb::bench
