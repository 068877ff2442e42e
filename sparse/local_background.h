// A smooth local background under a candidate: a quadratic in x, y, z (linear with few samples,
// constant with very few) fitted by least squares to the samples around it, then refitted once
// without the samples more than 3 robust sigmas (1.4826 MAD) off the first fit: a fragment of
// another material or a neighbouring pore in the ring does not bend it. No OpenVDB.
#pragma once
#include <array>
#include <vector>

namespace ctvdb::sparse {

struct BackgroundSample {
  double x, y, z, value;
};

class LocalBackground {
 public:
  // centre: a point near the samples' middle (for conditioning); fallback: the level when there
  // are no samples at all.
  // residuals: when given, each sample's residual about the final fit, in the samples' order.
  static LocalBackground fit(const std::vector<BackgroundSample>& samples, const std::array<double, 3>& centre,
                             double fallback, std::vector<double>* residuals = nullptr);
  double operator()(double x, double y, double z) const {  // the terms in order, as basis() lists them
    const double u = (x - centre_[0]) * scale_, v = (y - centre_[1]) * scale_, w = (z - centre_[2]) * scale_;
    const auto& c = coefficients_;
    double s = 0.0;
    s += c[0] * 1.0;
    if (terms_ == 1) return s;
    s += c[1] * u;
    s += c[2] * v;
    s += c[3] * w;
    if (terms_ == 4) return s;
    s += c[4] * (u * u);
    s += c[5] * (v * v);
    s += c[6] * (w * w);
    s += c[7] * (u * v);
    s += c[8] * (u * w);
    s += c[9] * (v * w);
    return s;
  }
  int terms() const { return terms_; }  // 1, 4 or 10
  // 1.4826 x the median absolute residual of the samples about the fit: the local noise (0 when
  // there were too few samples to fit).
  double residualSigma() const { return residualSigma_; }

 private:
  std::array<double, 10> coefficients_{};
  std::array<double, 3> centre_{};
  double scale_ = 1;
  int terms_ = 1;
  double residualSigma_ = 0;
};

}  // namespace ctvdb::sparse
