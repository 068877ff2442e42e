// One LH trace along sign * gradient from a voxel (thesis §3.4.1), as the tracers step it
// (sparse/lh_blocks.h's Tracer one lane at a time, sparse/lh_lanes_avx2.h four in a vector), and
// the constants every step of every trace shares.
#pragma once
#include "sparse/block_gradient.h"

namespace ctvdb::sparse::lh_detail {

struct Trace {
  double pos[3] = {0.0, 0.0, 0.0}, g[3] = {0.0, 0.0, 0.0};
  double bestMag2 = 0.0, bestValue = 0.0;  // the lowest-gradient sample so far (the start included)
  double sign = 1.0;
  double result = 0.0;  // the density (stored units) where the trace ended
  bool done = false, limited = false;

  Trace() = default;
  Trace(const double p[3], const double g0[3], double mag0, double v0, double s)
      : pos{p[0], p[1], p[2]}, g{g0[0], g0[1], g0[2]}, bestMag2(mag0 * mag0), bestValue(v0), sign(s) {}
  // Ends at the lowest-gradient sample so far: the step limit, the edge, or no direction left.
  void endLimited() {
    result = bestValue;
    limited = done = true;
  }
  // Ends at a homogeneous sample of density v.
  void endHomogeneous(double v) {
    result = v;
    done = true;
  }
};

// What a step needs besides the trace: index-space steps along the world gradient, the scan's
// last index per axis, the squared homogeneity threshold (stored units) and the step limit.
struct TraceConstants {
  explicit TraceConstants(const GradientScale& s) : scale(s) {}
  GradientScale scale;
  double invSpacing[3] = {1.0, 1.0, 1.0}, hi[3] = {0.0, 0.0, 0.0};
  double threshold2 = 0.0, step = 0.5;
  int maxSteps = 16;
};

}  // namespace ctvdb::sparse::lh_detail
