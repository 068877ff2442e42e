#include "bench/pod_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench/pareto_plot.h"

namespace ctvdb::bench {
namespace {

constexpr double kRidge = 1e-6;
const double kLogit90 = std::log(9.0);  // logit(0.9)

double logistic(double t) { return 1.0 / (1.0 + std::exp(-t)); }

}  // namespace

double PodCurve::pod(double size) const { return logistic(b0 + b1 * std::log(size)); }

PodCurve fitPod(const std::vector<HitMiss>& data) {
  PodCurve c;
  for (const auto& d : data) (d.hit ? c.hits : c.misses)++;
  c.a90 = c.a90_95 = std::nan("");
  if (c.hits == 0 || c.misses == 0) return c;
  double b0 = 0, b1 = 1;
  double i00 = 0, i01 = 0, i11 = 0;  // the Fisher information at the estimate
  for (int iter = 0; iter < 100; ++iter) {
    double g0 = 0, g1 = -kRidge * b1;
    i00 = 0, i01 = 0, i11 = kRidge;
    for (const auto& d : data) {
      const double x = std::log(d.size), p = logistic(b0 + b1 * x), w = p * (1 - p);
      const double r = (d.hit ? 1.0 : 0.0) - p;
      g0 += r;
      g1 += r * x;
      i00 += w;
      i01 += w * x;
      i11 += w * x * x;
    }
    const double det = i00 * i11 - i01 * i01;
    if (!(det > 0)) break;
    const double s0 = (i11 * g0 - i01 * g1) / det, s1 = (i00 * g1 - i01 * g0) / det;
    b0 += s0;
    b1 += s1;
    if (std::abs(s0) + std::abs(s1) < 1e-10) break;
  }
  c.b0 = b0;
  c.b1 = b1;
  const double det = i00 * i11 - i01 * i01;
  if (!(b1 > 0) || !(det > 0)) return c;
  const double g = (kLogit90 - b0) / b1;  // ln a90
  // Covariance = inverse information; gradient of g in (b0, b1).
  const double v00 = i11 / det, v01 = -i01 / det, v11 = i00 / det;
  const double d0 = -1.0 / b1, d1 = -g / b1;
  const double var = d0 * d0 * v00 + 2 * d0 * d1 * v01 + d1 * d1 * v11;
  c.a90 = std::exp(g);
  c.a90_95 = std::exp(g + 1.645 * std::sqrt(std::max(0.0, var)));
  return c;
}

std::string podCsv(const std::vector<HitMiss>& data, const PodCurve& curve) {
  std::string s = "size,hit,pod\n";
  char line[128];
  for (const auto& d : data) {
    std::snprintf(line, sizeof(line), "%.6g,%d,%.6g\n", d.size, d.hit ? 1 : 0, curve.pod(d.size));
    s += line;
  }
  return s;
}

namespace {

std::vector<PlotSeries> podSeries(const std::vector<std::pair<std::string, std::vector<HitMiss>>>& levels,
                                  const std::vector<PodCurve>& curves, PlotAxes& axes) {
  const std::array<std::uint8_t, 3> colours[] = {{40, 110, 200}, {230, 140, 20}, {200, 40, 40}, {60, 160, 60}};
  std::vector<PlotSeries> series;
  double lo = 1e30, hi = 0;
  for (const auto& [name, data] : levels)
    for (const auto& d : data) lo = std::min(lo, d.size), hi = std::max(hi, d.size);
  if (!(hi > lo)) hi = lo * 2 + 1;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const auto colour = colours[k % 4];
    PlotSeries curve{levels[k].first + " POD", colour, {}};
    for (int i = 0; i <= 100; ++i) {
      const double a = lo * std::pow(hi / lo, i / 100.0);
      curve.points.push_back({std::log(a), curves[k].pod(a)});
    }
    series.push_back(curve);
    if (std::isfinite(curves[k].a90))
      series.push_back({levels[k].first + " a90", colour, {{std::log(curves[k].a90), 0.0}, {std::log(curves[k].a90), 0.9}}});
  }
  axes = PlotAxes{std::log(lo), std::log(hi), 0.0, 1.0};
  return series;
}

}  // namespace

io::RgbImage podPlot(const std::vector<std::pair<std::string, std::vector<HitMiss>>>& levels,
                     const std::vector<PodCurve>& curves, int width, int height) {
  PlotAxes axes;
  const auto series = podSeries(levels, curves, axes);
  return plotSeries(series, axes, width, height);
}

std::string podLegend(const std::vector<std::pair<std::string, std::vector<HitMiss>>>& levels,
                      const std::vector<PodCurve>& curves) {
  PlotAxes axes;
  const auto series = podSeries(levels, curves, axes);
  return plotLegend(series, axes, "ln(equivalent diameter in voxels)", "probability of detection");
}

}  // namespace ctvdb::bench
