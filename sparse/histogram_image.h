// Histograms as pictures, as the thesis's panel draws them: log scale, capped (the air blob
// would flatten everything else), grey on black or colour-coded on white (purple, blue, cyan,
// green, yellow, orange, red from low to high counts). The histograms stay unscaled; only the
// picture is capped. No OpenVDB here: the viewer uses it too.
#pragma once
#include <cstdint>
#include <vector>

#include "io/png_writer.h"

namespace ctvdb::sparse {

struct HistogramImageOptions {
  bool colour = false;
  // Counts above the cap are drawn as the cap. 0: the 99th percentile of the non-empty bins.
  std::uint64_t cap = 0;
};

// The cap actually used for `counts` with these options.
std::uint64_t histogramCap(const std::vector<std::uint64_t>& counts, const HistogramImageOptions& options);

// Brightness in [0,1] of a count: log(1 + min(count, cap)) / log(1 + cap).
double histogramLevel(std::uint64_t count, std::uint64_t cap);

// The colour code for a level in (0, 1]; level 0 is the background.
void histogramColour(double level, bool colour, std::uint8_t rgb[3]);

// A 256x256 2D histogram (index y * 256 + x) as an image, y = 0 at the bottom.
io::RgbImage histogramImage2D(const std::vector<std::uint64_t>& counts, const HistogramImageOptions& options);

}  // namespace ctvdb::sparse
