// A tiny line plot for the accuracy bench: series of (x, y) points drawn as markers joined by a
// polyline on white, with axes and tick marks, into an io::RgbImage (no text: the caller writes
// what the axes and colours mean beside it, e.g. in a legend file or the CSV).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/png_writer.h"

namespace ctvdb::bench {

struct PlotSeries {
  std::string name;
  std::array<std::uint8_t, 3> colour{0, 0, 0};
  std::vector<std::array<double, 2>> points;  // (x, y); non-finite points are skipped
};

struct PlotAxes {
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;  // the data range shown (after any log the caller applied)
};

// The axes that hold every finite point of every series, padded by 5% (a flat range widened).
PlotAxes fitAxes(const std::vector<PlotSeries>& series);

// Draws the series (points in the order given, joined by a polyline) inside a margin, with an
// x and a y axis and ten tick marks on each.
io::RgbImage plotSeries(const std::vector<PlotSeries>& series, const PlotAxes& axes, int width = 640,
                        int height = 480);

// The colours of plotSeries, for a legend: "name: #rrggbb" lines plus the axes' ranges.
std::string plotLegend(const std::vector<PlotSeries>& series, const PlotAxes& axes, const std::string& xLabel,
                       const std::string& yLabel);

}  // namespace ctvdb::bench
