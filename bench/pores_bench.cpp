// ctvdb bench pores SCAN: LH time, feature-size time at maximum pore sizes 3072 and 10240 side by
// side, and pore labelling and measurement time, in one run.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "bench/benchmarks.h"
#include "bench/process_memory.h"
#include "sparse/lh.h"
#include "sparse/load_scan.h"
#include "sparse/pore_defaults.h"
#include "sparse/scan_cache.h"

namespace ctvdb::bench {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

void benchPores(const PoresBenchArgs& a) {
  auto t0 = Clock::now();
  const sparse::Volume v = sparse::loadScan(a.scan.path, sparse::loadOptions(a.scan));
  const double ingest = since(t0);
  t0 = Clock::now();
  const sparse::ScanAnalysis an = sparse::analyzeScan(v, sparse::ScanCache(false));
  const double analysis = since(t0);
  const double voxels = static_cast<double>(v.scan().voxelCount());
  sparse::PoreSettings s = sparse::derivePoreSettings(an.histograms, v.scan().voxelCount());
  nlohmann::json j;
  j["scan"] = a.scan.path;
  j["voxels"] = voxels;
  j["threads"] = threadsInForce();
  j["ingest_seconds"] = ingest;
  j["leaf_stats_and_histograms_seconds"] = analysis;
  double fsSeconds[2] = {0, 0};
  std::size_t poreCount = 0;
  double measureSeconds = 0;
  const std::int64_t maxima[2] = {3072, 10240};
  for (int i = 0; i < 2; ++i) {
    s.features.maxSize = maxima[i];
    t0 = Clock::now();
    const sparse::FeatureSize fs = sparse::computeFeatureSize(v, an.stats, s.features);
    fsSeconds[i] = since(t0);
    if (i == 1) {
      t0 = Clock::now();
      poreCount = sparse::findPores(v, fs, s.pores).size();
      measureSeconds = since(t0);
    }
  }
  j["feature_size_seconds_max_3072"] = fsSeconds[0];
  j["feature_size_seconds_max_10240"] = fsSeconds[1];
  j["feature_size_ratio_10240_over_3072"] = fsSeconds[1] / fsSeconds[0];
  j["feature_size_Mvoxels_per_s"] = voxels / fsSeconds[1] / 1e6;
  j["pore_objects_and_measurement_seconds"] = measureSeconds;
  j["pores"] = poreCount;
  if (!a.skipLh) {
    t0 = Clock::now();
    const sparse::LhVolume lh = sparse::computeLh(v, sparse::LhOptions{}, nullptr, &an.histograms);
    const double lhSeconds = since(t0);
    j["lh_seconds"] = lhSeconds;
    j["lh_Mvoxels_per_s"] = voxels / lhSeconds / 1e6;
  }
  if (a.json) std::cout << j.dump(2) << std::endl;
  else
    for (auto it = j.begin(); it != j.end(); ++it) std::printf("%-40s %s\n", it.key().c_str(), it.value().dump().c_str());
}

}  // namespace ctvdb::bench
