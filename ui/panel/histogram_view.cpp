#include "ui/panel/histogram_view.h"

#include <algorithm>
#include <cmath>

#include "sparse/histogram_image.h"

namespace ctvdb::panel {

std::uint64_t histogramViewCap(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options) {
  if (options.capFraction > 0) {
    std::uint64_t largest = 0;
    for (auto c : counts) largest = std::max(largest, c);
    const double cap = std::round(std::min(1.0, options.capFraction) * static_cast<double>(largest));
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(cap));
  }
  return sparse::histogramCap(counts, sparse::HistogramImageOptions{});
}

std::vector<std::uint8_t> histogramImageRgba(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options) {
  constexpr int n = 256;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(n) * n * 4, 255);
  const std::uint64_t cap = histogramViewCap(counts, options);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t bin = static_cast<std::size_t>(n - 1 - y) * n + x;
      const std::uint64_t c = bin < counts.size() ? counts[bin] : 0;
      std::uint8_t* px = &out[(static_cast<std::size_t>(y) * n + x) * 4];
      sparse::histogramColour(sparse::histogramLevel(c, cap), options.colour, px);
    }
  return out;
}

std::vector<double> histogramBars(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options) {
  const std::uint64_t cap = histogramViewCap(counts, options);
  std::vector<double> bars;
  bars.reserve(counts.size());
  for (auto c : counts) bars.push_back(sparse::histogramLevel(c, cap));
  return bars;
}

}  // namespace ctvdb::panel
