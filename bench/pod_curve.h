// The probability of detection as NDT reports it (MIL-HDBK-1823A, hit/miss data): each true
// flaw of size a (here a pore's equivalent diameter) is a hit or a miss, and
//   POD(a) = 1 / (1 + exp(-(b0 + b1 ln a)))
// is fitted by maximum likelihood (Newton's method; a tiny ridge keeps it finite when hits and
// misses do not overlap). a90 is the size found with probability 0.9; a90/95 the upper 95 %
// confidence bound on it, from the fit's covariance (the inverse Fisher information) by the delta
// method (Wald), as the handbook's original hit/miss analysis does.
#pragma once
#include <string>
#include <vector>

#include "io/png_writer.h"

namespace ctvdb::bench {

struct HitMiss {
  double size = 0;  // > 0
  bool hit = false;
};

struct PodCurve {
  double b0 = 0, b1 = 0;
  double a90 = 0, a90_95 = 0;  // NaN when the fit has no slope (all hits or all misses)
  int hits = 0, misses = 0;
  double pod(double size) const;
};

PodCurve fitPod(const std::vector<HitMiss>& data);

// CSV: size, hit (0/1) for the data, then the fitted curve on a grid.
std::string podCsv(const std::vector<HitMiss>& data, const PodCurve& curve);
// The fitted curves over ln(size), one colour a level, a90 as a vertical marker: series of
// bench/pareto_plot.h.
io::RgbImage podPlot(const std::vector<std::pair<std::string, std::vector<HitMiss>>>& levels,
                     const std::vector<PodCurve>& curves, int width = 720, int height = 480);
// What the plot's colours and axes mean (bench/pareto_plot.h's legend).
std::string podLegend(const std::vector<std::pair<std::string, std::vector<HitMiss>>>& levels,
                      const std::vector<PodCurve>& curves);

}  // namespace ctvdb::bench
