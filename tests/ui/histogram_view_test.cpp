// Histogram pictures for the panels: orientation, cap slider, colour code.
#include <gtest/gtest.h>

#include <cmath>

#include "sparse/histogram_image.h"
#include "ui/panel/histogram_view.h"

namespace ctvdb::panel {
namespace {

TEST(HistogramView, TheImageIsInCanvasOrientationWithTheCapAsAFraction) {
  std::vector<std::uint64_t> counts(256 * 256, 0);
  counts[0 * 256 + 10] = 1000;  // gradient row 0, density 10: the bottom of the canvas
  counts[200 * 256 + 20] = 10;
  HistogramViewOptions o;
  o.capFraction = 1.0;
  EXPECT_EQ(histogramViewCap(counts, o), 1000u);
  auto img = histogramImageRgba(counts, o);
  ASSERT_EQ(img.size(), 256u * 256 * 4);
  auto at = [&](int x, int y, int c) { return img[(static_cast<std::size_t>(y) * 256 + x) * 4 + c]; };
  EXPECT_EQ(at(10, 255, 0), 255) << "row 0 is the bottom line";
  EXPECT_EQ(at(10, 255, 3), 255);
  EXPECT_EQ(at(10, 0, 0), 0);
  const int level10 = at(20, 55, 0);
  EXPECT_GT(level10, 0);
  EXPECT_LT(level10, 255) << "log scale, not saturated";
  // A lower cap brightens the rare bin; at cap 10 it is white.
  o.capFraction = 0.01;
  EXPECT_EQ(histogramViewCap(counts, o), 10u);
  img = histogramImageRgba(counts, o);
  EXPECT_EQ(at(20, 55, 0), 255);
  // 0: the percentile default of `ctvdb histogram`.
  o.capFraction = 0;
  EXPECT_EQ(histogramViewCap(counts, o), sparse::histogramCap(counts, {}));
  // Colour-coded: white background, red at the top of the scale.
  o.colour = true;
  o.capFraction = 1;
  img = histogramImageRgba(counts, o);
  EXPECT_EQ(at(0, 0, 0), 255);
  EXPECT_EQ(at(0, 0, 2), 255);
  std::uint8_t red[3];
  sparse::histogramColour(1.0, true, red);
  EXPECT_EQ(at(10, 255, 0), red[0]);
  EXPECT_EQ(at(10, 255, 1), red[1]);
}

TEST(HistogramView, BarsAreLogLevels) {
  const std::vector<std::uint64_t> counts{0, 1, 9, 99, 5000};
  HistogramViewOptions o;
  o.capFraction = 99.0 / 5000;
  const auto bars = histogramBars(counts, o);
  ASSERT_EQ(bars.size(), 5u);
  EXPECT_DOUBLE_EQ(bars[0], 0);
  EXPECT_NEAR(bars[2], std::log(10.0) / std::log(100.0), 1e-12);
  EXPECT_DOUBLE_EQ(bars[3], 1);
  EXPECT_DOUBLE_EQ(bars[4], 1) << "capped";
}

}  // namespace
}  // namespace ctvdb::panel
