// ctvdb bench lh SCAN: mirrored LH values over the whole scan (the median time of 5 runs, M
// voxels/s, traced voxels), the scalar lanes' time beside it (runs alternating; their values
// compared), and what accuracy costs in time: a row per (step, maxSteps) in
// {0.25, 0.5, 1} x {4, 8, 16, 32}
// with its time and its error against a reference traced with step 0.1 and 200 steps.
// Error measure: absolute difference of the LH values (as read) from the reference's, the mean
// over both values of the voxels whose reference pair is not (v, v), and the max over all voxels;
// also as a percentage of the scan's value range.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "bench/benchmarks.h"
#include "bench/process_memory.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/load_scan.h"

namespace ctvdb::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kLhRuns = 5;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

// The headline runs: kLhRuns of o after a warm-up, each followed by one with the scalar lanes.
struct HeadlineRuns {
  std::vector<double> seconds, scalarSeconds;
  sparse::LhVolume lh, lhScalar;
};

// The median of kLhRuns timed runs after a warm-up (thread pool, allocator, caches), as the
// render bench takes the median frame: one run on this shared machine varies by 20 %. Each run
// is followed by one with the scalar lanes, so that a drift in the machine moves both.
HeadlineRuns timeHeadline(const sparse::Volume& v, const sparse::LhOptions& o) {
  sparse::LhOptions scalar = o;
  scalar.vectorLanes = false;
  sparse::computeLh(v, o);
  sparse::computeLh(v, scalar);
  HeadlineRuns r;
  for (int i = 0; i < kLhRuns; ++i) {
    auto t0 = Clock::now();
    r.lh = sparse::computeLh(v, o);
    r.seconds.push_back(secondsSince(t0));
    t0 = Clock::now();
    r.lhScalar = sparse::computeLh(v, scalar);
    r.scalarSeconds.push_back(secondsSince(t0));
  }
  return r;
}

// The headline's figures and the scalar lanes' beside them.
void putHeadline(const HeadlineRuns& r, const sparse::Volume& v, const sparse::LhOptions& o, nlohmann::json& j) {
  const double voxels = static_cast<double>(v.scan().voxelCount());
  const double seconds = median(r.seconds), scalarSeconds = median(r.scalarSeconds);
  const sparse::LhError lanesDiffer = sparse::lhError(r.lhScalar, r.lh, v);
  j["threshold"] = r.lh.threshold();
  j["lh_seconds"] = seconds;
  j["lh_seconds_each_run"] = r.seconds;
  j["lh_Mvoxels_per_s"] = voxels / seconds / 1e6;
  j["vector_lanes"] = o.vectorLanes && sparse::lhVectorLanesAvailable();
  j["scalar_lanes"] = {{"seconds", scalarSeconds},
                       {"seconds_each_run", r.scalarSeconds},
                       {"Mvoxels_per_s", voxels / scalarSeconds / 1e6},
                       {"speedup_of_the_headline", scalarSeconds / seconds},
                       {"same_values", lanesDiffer.maxAbs == 0.0 && r.lhScalar.tracedVoxels() == r.lh.tracedVoxels() &&
                                           r.lhScalar.limitedTraces() == r.lh.limitedTraces()}};
  j["traced_voxels"] = r.lh.tracedVoxels();
  j["traced_fraction"] = r.lh.tracedVoxels() / voxels;
  j["limited_traces"] = r.lh.limitedTraces();
}

// A row per (step, maxSteps) in {0.25, 0.5, 1} x {4, 8, 16, 32}: its time and its error against
// ref; printed as a table unless `quiet`.
nlohmann::json accuracyTable(const sparse::Volume& v, const sparse::LhOptions& o, const sparse::LhVolume& ref, bool quiet) {
  const double voxels = static_cast<double>(v.scan().voxelCount());
  const double range = v.info().maxValue - v.info().minValue;
  nlohmann::json rows = nlohmann::json::array();
  if (!quiet)
    std::printf("%-6s %-9s %-10s %-12s %-14s %-12s %-12s %-10s\n", "step", "maxSteps", "seconds", "Mvoxels/s",
                "limited", "mean_abs", "max_abs", "mean_pct");
  for (double step : {0.25, 0.5, 1.0})
    for (int maxSteps : {4, 8, 16, 32}) {
      sparse::LhOptions r = o;
      r.stepSize = step;
      r.maxSteps = maxSteps;
      const auto t0 = Clock::now();
      const sparse::LhVolume test = sparse::computeLh(v, r);
      const double s = secondsSince(t0);
      const sparse::LhError e = sparse::lhError(test, ref, v);
      const double pct = range > 0 ? 100.0 * e.meanAbs / range : 0.0;
      rows.push_back({{"step", step}, {"max_steps", maxSteps}, {"seconds", s}, {"Mvoxels_per_s", voxels / s / 1e6},
                      {"limited_traces", test.limitedTraces()}, {"mean_abs_error", e.meanAbs},
                      {"max_abs_error", e.maxAbs}, {"mean_abs_error_pct_of_range", pct},
                      {"max_abs_error_pct_of_range", range > 0 ? 100.0 * e.maxAbs / range : 0.0},
                      {"voxels_in_mean", e.voxels}});
      if (!quiet)
        std::printf("%-6g %-9d %-10.3f %-12.1f %-14lld %-12.4g %-12.4g %-10.3f\n", step, maxSteps, s, voxels / s / 1e6,
                    static_cast<long long>(test.limitedTraces()), e.meanAbs, e.maxAbs, pct);
    }
  return rows;
}

}  // namespace

void benchLh(const LhBenchArgs& a) {
  const sparse::Volume v = sparse::loadScan(a.scan.path, sparse::loadOptions(a.scan));
  auto t0 = Clock::now();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const sparse::Histograms h = sparse::computeHistograms(v, stats.gradientMax);
  const double analysisSeconds = secondsSince(t0);

  sparse::LhOptions o;
  o.stepSize = a.step;
  o.maxSteps = a.maxSteps;
  o.homogeneityThreshold = sparse::deriveHomogeneityThreshold(v, h);
  nlohmann::json j;
  j["scan"] = a.scan.path;
  j["voxels"] = static_cast<double>(v.scan().voxelCount());
  j["threads"] = threadsInForce();
  j["analysis_seconds"] = analysisSeconds;
  j["gradient_max"] = stats.gradientMax;
  j["step"] = a.step;
  j["max_steps"] = a.maxSteps;
  putHeadline(timeHeadline(v, o), v, o, j);

  sparse::LhOptions refOptions = o;
  refOptions.stepSize = 0.1;
  refOptions.maxSteps = 200;
  t0 = Clock::now();
  const sparse::LhVolume ref = sparse::computeLh(v, refOptions);
  j["reference"] = {{"step", 0.1}, {"max_steps", 200}, {"seconds", secondsSince(t0)},
                    {"limited_traces", ref.limitedTraces()}};
  j["error_measure"] =
      "|LH - reference LH| in values as read: mean over both values of the voxels whose reference pair is not (v,v); "
      "max over all voxels; pct = of the scan's value range";
  j["accuracy_table"] = accuracyTable(v, o, ref, a.json);
  if (a.json) {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "accuracy_table") std::printf("%-34s %s\n", it.key().c_str(), it.value().dump().c_str());
}

}  // namespace ctvdb::bench
