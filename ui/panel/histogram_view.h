// Histograms as the panels' background pictures (thesis §3.1, A.3 part 3): log scale, a cap, grey
// on black or colour-coded on white. The colour code, log level and percentile cap are
// sparse/histogram_image.h's (shared with `ctvdb histogram`); this adds the panel's cap slider
// (a fraction of the largest count) and RGBA8 output in the canvas's orientation for a texture.
#pragma once
#include <cstdint>
#include <vector>

namespace ctvdb::panel {

struct HistogramViewOptions {
  bool colour = false;      // Alt+O: colour-coded on white instead of grey on black
  // The cap slider: counts above capFraction * (largest count), rounded to a whole count and at
  // least 1, are drawn as the cap. 1 shows the
  // whole range; smaller values bring out the rare bins. <= 0: the 99th percentile of the
  // non-empty bins (sparse::histogramCap's default, as `ctvdb histogram` draws it).
  double capFraction = 0.0;
};

// The cap used for counts under these options (>= 1).
std::uint64_t histogramViewCap(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options);

// A 256 x 256 2D histogram (index row * 256 + column, row 0 = gradient bin 0) as 256 x 256 RGBA8
// pixels, TOP row first, in canvas orientation: pixel (x, y) shows column x, row 255 - y, so the
// canvas point (x + 0.5, y + 0.5) lies on its own bin. Alpha is 255.
std::vector<std::uint8_t> histogramImageRgba(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options);

// A 1D histogram's bars for the 1D panel: per bin log(1 + min(count, cap)) / log(1 + cap) in [0,1].
std::vector<double> histogramBars(const std::vector<std::uint64_t>& counts, const HistogramViewOptions& options);

}  // namespace ctvdb::panel
