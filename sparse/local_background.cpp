#include "sparse/local_background.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace ctvdb::sparse {
namespace {

constexpr int kMinLinear = 12;     // samples for a plane
constexpr int kMinQuadratic = 40;  // samples for a quadric

// The polynomial's terms at a point in the fit's normalised coordinates (operator() in the
// header evaluates them in this order).
void basis(double u, double v, double w, int terms, double* out) {
  out[0] = 1;
  if (terms == 1) return;
  out[1] = u, out[2] = v, out[3] = w;
  if (terms == 4) return;
  out[4] = u * u, out[5] = v * v, out[6] = w * w, out[7] = u * v, out[8] = u * w, out[9] = v * w;
}

double median(std::vector<double>& v) {  // reorders v
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

LocalBackground LocalBackground::fit(const std::vector<BackgroundSample>& samples, const std::array<double, 3>& centre,
                                     double fallback, std::vector<double>* residualsOut) {
  LocalBackground b;
  b.centre_ = centre;
  double extent = 1;
  for (const auto& s : samples)
    extent = std::max({extent, std::abs(s.x - centre[0]), std::abs(s.y - centre[1]), std::abs(s.z - centre[2])});
  b.scale_ = 1.0 / extent;
  const int n = static_cast<int>(samples.size());
  b.terms_ = n >= kMinQuadratic ? 10 : (n >= kMinLinear ? 4 : 1);
  if (b.terms_ == 1) {
    std::vector<double> values;
    for (const auto& s : samples) values.push_back(s.value);
    b.coefficients_[0] = values.empty() ? fallback : median(values);
    if (residualsOut) {
      residualsOut->clear();
      for (const auto& s : samples) residualsOut->push_back(s.value - b.coefficients_[0]);
    }
    return b;
  }
  std::vector<char> use(samples.size(), 1);
  std::vector<double> residuals(samples.size()), absolute;
  absolute.reserve(samples.size());
  for (int pass = 0; pass < 2; ++pass) {
    // The normal equations (a 10x10 at most, well conditioned in the normalised coordinates).
    const int m = b.terms_;
    double normal[10][10] = {}, rhs[10] = {};
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      double t[10];
      basis((samples[i].x - centre[0]) * b.scale_, (samples[i].y - centre[1]) * b.scale_,
            (samples[i].z - centre[2]) * b.scale_, m, t);
      for (int r = 0; r < m; ++r) {
        rhs[r] += samples[i].value * t[r];
        for (int k = 0; k <= r; ++k) normal[r][k] += t[r] * t[k];
      }
    }
    Eigen::MatrixXd a(m, m);
    Eigen::VectorXd y(m);
    for (int r = 0; r < m; ++r) {
      y(r) = rhs[r];
      for (int k = 0; k <= r; ++k) a(r, k) = a(k, r) = normal[r][k];
    }
    const Eigen::VectorXd c = a.ldlt().solve(y);
    for (int k = 0; k < b.terms_; ++k) b.coefficients_[k] = c(k);
    for (int i = 0; i < n; ++i) residuals[i] = samples[i].value - b(samples[i].x, samples[i].y, samples[i].z);
    absolute.clear();
    for (double r : residuals) absolute.push_back(std::abs(r));
    const double robustSigma = 1.4826 * median(absolute);
    b.residualSigma_ = robustSigma;
    if (residualsOut) *residualsOut = residuals;
    if (pass == 1) break;
    if (!(robustSigma > 0)) break;
    int kept = 0;
    for (int i = 0; i < n; ++i) kept += use[i] = std::abs(residuals[i]) <= 3.0 * robustSigma;
    if (kept == n || kept < (b.terms_ == 10 ? kMinQuadratic : kMinLinear)) break;
  }
  return b;
}

}  // namespace ctvdb::sparse
