#include "bench/pareto_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ctvdb::bench {
namespace {

constexpr int kMargin = 40;

void setPixel(io::RgbImage& img, int x, int y, const std::array<std::uint8_t, 3>& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = img.pixel(x, y);
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}

// Bresenham, two pixels thick.
void drawLine(io::RgbImage& img, int x0, int y0, int x1, int y1, const std::array<std::uint8_t, 3>& c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    setPixel(img, x0, y0, c);
    setPixel(img, x0 + 1, y0, c);
    setPixel(img, x0, y0 + 1, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void drawMarker(io::RgbImage& img, int x, int y, const std::array<std::uint8_t, 3>& c) {
  for (int j = -3; j <= 3; ++j)
    for (int i = -3; i <= 3; ++i) setPixel(img, x + i, y + j, c);
}

bool finite(const std::array<double, 2>& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

}  // namespace

PlotAxes fitAxes(const std::vector<PlotSeries>& series) {
  PlotAxes a{1e300, -1e300, 1e300, -1e300};
  for (const auto& s : series)
    for (const auto& p : s.points) {
      if (!finite(p)) continue;
      a.xMin = std::min(a.xMin, p[0]);
      a.xMax = std::max(a.xMax, p[0]);
      a.yMin = std::min(a.yMin, p[1]);
      a.yMax = std::max(a.yMax, p[1]);
    }
  if (a.xMin > a.xMax) return PlotAxes{};
  auto pad = [](double& lo, double& hi) {
    if (hi - lo < 1e-12) {
      lo -= 0.5;
      hi += 0.5;
    }
    const double d = 0.05 * (hi - lo);
    lo -= d;
    hi += d;
  };
  pad(a.xMin, a.xMax);
  pad(a.yMin, a.yMax);
  return a;
}

io::RgbImage plotSeries(const std::vector<PlotSeries>& series, const PlotAxes& axes, int width, int height) {
  io::RgbImage img;
  img.resize(width, height);
  std::fill(img.rgb.begin(), img.rgb.end(), std::uint8_t{255});
  const int x0 = kMargin, x1 = width - kMargin / 2, y0 = height - kMargin, y1 = kMargin / 2;
  const std::array<std::uint8_t, 3> black{0, 0, 0}, grid{225, 225, 225};
  for (int t = 0; t <= 10; ++t) {
    const int gx = x0 + (x1 - x0) * t / 10, gy = y0 + (y1 - y0) * t / 10;
    drawLine(img, gx, y0, gx, y1, grid);
    drawLine(img, x0, gy, x1, gy, grid);
    drawLine(img, gx, y0, gx, y0 + 5, black);
    drawLine(img, x0 - 5, gy, x0, gy, black);
  }
  drawLine(img, x0, y0, x1, y0, black);
  drawLine(img, x0, y0, x0, y1, black);
  auto px = [&](double x) {
    return x0 + static_cast<int>(std::lround((x - axes.xMin) / (axes.xMax - axes.xMin) * (x1 - x0)));
  };
  auto py = [&](double y) {
    return y0 + static_cast<int>(std::lround((y - axes.yMin) / (axes.yMax - axes.yMin) * (y1 - y0)));
  };
  for (const auto& s : series) {
    const std::array<double, 2>* prev = nullptr;
    for (const auto& p : s.points) {
      if (!finite(p)) continue;
      if (prev) drawLine(img, px((*prev)[0]), py((*prev)[1]), px(p[0]), py(p[1]), s.colour);
      prev = &p;
    }
    for (const auto& p : s.points)
      if (finite(p)) drawMarker(img, px(p[0]), py(p[1]), s.colour);
  }
  return img;
}

std::string plotLegend(const std::vector<PlotSeries>& series, const PlotAxes& axes, const std::string& xLabel,
                       const std::string& yLabel) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "x: %s, %g to %g (10 ticks)\ny: %s, %g to %g (10 ticks)\n", xLabel.c_str(),
                axes.xMin, axes.xMax, yLabel.c_str(), axes.yMin, axes.yMax);
  out += line;
  for (const auto& s : series) {
    std::snprintf(line, sizeof line, "#%02x%02x%02x: %s\n", s.colour[0], s.colour[1], s.colour[2], s.name.c_str());
    out += line;
  }
  return out;
}

}  // namespace ctvdb::bench
