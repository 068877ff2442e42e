#include "gpu/preintegration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace ctvdb::gpu {

std::vector<std::array<float, 4>> preintegrationTable(const std::vector<std::array<float, 4>>& lut, double stepVoxels,
                                                      int subSteps) {
  const int n = static_cast<int>(lut.size());
  if (n < 2) throw std::invalid_argument("preintegrationTable: the LUT needs at least two entries");
  if (!(stepVoxels > 0) || subSteps < 1) throw std::invalid_argument("preintegrationTable: bad step");
  // The LUT (linear between entries) at LUT coordinate x: colour and extinction -ln(1 - a).
  const auto at = [&](double x, double* tau, double rgb[3]) {
    const int i0 = std::clamp(static_cast<int>(std::floor(x)), 0, n - 2);
    const double w = std::clamp(x - i0, 0.0, 1.0);
    const double a = (1 - w) * lut[i0][3] + w * lut[i0 + 1][3];
    *tau = -std::log(1.0 - std::clamp(a, 0.0, 1.0 - 1e-7));
    for (int c = 0; c < 3; ++c) rgb[c] = (1 - w) * lut[i0][c] + w * lut[i0 + 1][c];
  };
  // Integral tables at the entries (midpoint rule, subSteps per cell): T(i) = int_0^i tau dx,
  // K(i) = int_0^i rgb tau dx.
  std::vector<double> T(n, 0.0);
  std::vector<std::array<double, 3>> K(n, {0, 0, 0});
  for (int i = 1; i < n; ++i) {
    T[i] = T[i - 1];
    K[i] = K[i - 1];
    for (int s = 0; s < subSteps; ++s) {
      double tau, rgb[3];
      at(i - 1 + (s + 0.5) / subSteps, &tau, rgb);
      T[i] += tau / subSteps;
      for (int c = 0; c < 3; ++c) K[i][c] += rgb[c] * tau / subSteps;
    }
  }
  std::vector<std::array<float, 4>> table(static_cast<std::size_t>(n) * n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& rows) {
    for (int b = rows.begin(); b != rows.end(); ++b)
      for (int f = 0; f < n; ++f) {
        double tau, rgb[3];
        if (f == b) {
          at(f, &tau, rgb);
        } else {  // the mean extinction and the extinction-weighted mean colour over [f, b]
          tau = (T[b] - T[f]) / (b - f);
          const double dT = T[b] - T[f];
          for (int c = 0; c < 3; ++c) rgb[c] = dT != 0 ? (K[b][c] - K[f][c]) / dT : 0.0;
        }
        const double alpha = 1.0 - std::exp(-tau * stepVoxels);
        table[static_cast<std::size_t>(b) * n + f] = {float(rgb[0] * alpha), float(rgb[1] * alpha), float(rgb[2] * alpha),
                                                      float(alpha)};
      }
  });
  return table;
}

}  // namespace ctvdb::gpu
