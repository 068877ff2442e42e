#include "sparse/histogram_image.h"

#include <algorithm>
#include <cmath>

namespace ctvdb::sparse {

std::uint64_t histogramCap(const std::vector<std::uint64_t>& counts, const HistogramImageOptions& options) {
  if (options.cap > 0) return options.cap;
  std::vector<std::uint64_t> nonEmpty;
  for (auto c : counts)
    if (c) nonEmpty.push_back(c);
  if (nonEmpty.empty()) return 1;
  const std::size_t k = std::min(nonEmpty.size() - 1, nonEmpty.size() * 99 / 100);
  std::nth_element(nonEmpty.begin(), nonEmpty.begin() + static_cast<std::ptrdiff_t>(k), nonEmpty.end());
  return std::max<std::uint64_t>(1, nonEmpty[k]);
}

double histogramLevel(std::uint64_t count, std::uint64_t cap) {
  if (count == 0) return 0.0;
  if (cap <= 1) return 1.0;
  return std::log1p(static_cast<double>(std::min(count, cap))) / std::log1p(static_cast<double>(cap));
}

void histogramColour(double level, bool colour, std::uint8_t rgb[3]) {
  if (!colour) {
    const auto v = static_cast<std::uint8_t>(std::lround(std::clamp(level, 0.0, 1.0) * 255.0));
    rgb[0] = rgb[1] = rgb[2] = v;
    return;
  }
  if (level <= 0.0) {
    rgb[0] = rgb[1] = rgb[2] = 255;  // white background
    return;
  }
  // purple, blue, cyan, green, yellow, orange, red
  static const double stops[7][3] = {{128, 0, 160}, {0, 0, 255}, {0, 220, 255}, {0, 200, 0},
                                     {255, 240, 0}, {255, 140, 0}, {220, 0, 0}};
  const double t = std::clamp(level, 0.0, 1.0) * 6.0;
  const int i = std::min(5, static_cast<int>(t));
  const double f = t - i;
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<std::uint8_t>(std::lround(stops[i][c] * (1 - f) + stops[i + 1][c] * f));
}

io::RgbImage histogramImage2D(const std::vector<std::uint64_t>& counts, const HistogramImageOptions& options) {
  io::RgbImage image;
  image.resize(256, 256);
  const std::uint64_t cap = histogramCap(counts, options);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      histogramColour(histogramLevel(counts[static_cast<std::size_t>(y) * 256 + x], cap), options.colour,
                      image.pixel(x, 255 - y));
  return image;
}

}  // namespace ctvdb::sparse
