// ctvdb bench pores-accuracy: pore detection scored against the truth on CT reconstructions the
// project simulates itself (io/ct_phantom.h: fan-beam projections with a polychromatic beam,
// Poisson noise, detector blur and gain errors, filtered back-projection), at each noise level
// (--ct-preset), several seeds each, with the derived defaults:
//   - recall, precision and the median volume error per radius band (sparse/pore_validation.h);
//   - the CNR of a 1.5-voxel pore: (material level - the value at the pore's centre) / sigma;
//   - the empirical false-alarm estimate against the false pores counted, at the derived cut
//     and at looser cuts where it predicts 2, 5 and 10;
//   - the probability of detection (bench/pod_curve.h): a90 and a90/95;
//   - reproducibility: porosity and the pore count (r_eq >= 1.5) with --threshold moved by
//     +-5 % of the air-material gap.
// --analytic scores the analytic phantom (noise added to a clean volume) instead, as before.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/benchmarks.h"
#include "bench/pod_curve.h"
#include "io/atomic_file.h"
#include "io/ct_phantom.h"
#include "io/input_error.h"
#include "io/phantom.h"
#include "sparse/ingest.h"
#include "sparse/pore_defaults.h"
#include "sparse/pore_search.h"
#include "sparse/pore_validation.h"
#include "sparse/porosity.h"
#include "sparse/scan_cache.h"

namespace ctvdb::bench {
namespace {

// The truth of one phantom: a group of touching pores is one object at its volume-weighted centre.
std::vector<sparse::TruthPore> truthOf(const io::PhantomSource& phantom) {
  const nlohmann::json t = io::phantomTruth(phantom);
  std::vector<sparse::TruthPore> out;
  for (const auto& g : t["groups"]) {
    sparse::TruthPore p;
    p.group = g["group"].get<int>();
    p.volumeVoxels = g["volume_voxels"].get<double>();
    double w = 0;
    for (const auto& q : t["pores"])
      if (q["group"] == g["group"]) {
        const double v = q["volume_voxels"].get<double>();
        for (int k = 0; k < 3; ++k) p.center[k] += v * q["center_index"][k].get<double>();
        w += v;
      }
    for (double& c : p.center) c /= w;
    out.push_back(p);
  }
  return out;
}

double trilinear(const sparse::Volume& v, const std::array<double, 3>& c) {
  const std::int64_t x0 = std::int64_t(std::floor(c[0])), y0 = std::int64_t(std::floor(c[1])), z0 = std::int64_t(std::floor(c[2]));
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const double w = (dx ? c[0] - x0 : 1 - (c[0] - x0)) * (dy ? c[1] - y0 : 1 - (c[1] - y0)) * (dz ? c[2] - z0 : 1 - (c[2] - z0));
    sum += w * v.value(x0 + dx, y0 + dy, z0 + dz);
  }
  return sum;
}

// One noise level's results, summed over its seeds.
struct Level {
  std::string name;
  std::vector<sparse::TruthPore> truth;  // of every seed, x shifted apart
  std::vector<sparse::Pore> found;
  std::vector<HitMiss> hitMiss;
  double cnrSum = 0;
  int cnrCount = 0;
  // false alarms: predicted and counted, at the derived cut and at cuts predicting 2, 5, 10
  std::array<double, 4> predicted{}, counted{};
  double porosity[3] = {0, 0, 0};  // at -5 %, the derived threshold, +5 %
  int count15[3] = {0, 0, 0};      // pores of r_eq >= 1.5 voxels
  double seconds = 0;
};

constexpr std::array<double, 4> kFalseAlarmLevels = {0.5, 2, 5, 10};

sparse::PoreSettings settingsFor(const sparse::ScanAnalysis& an, const sparse::Volume& v, int connectivity) {
  sparse::PoreSettings s = sparse::derivePoreSettings(an.histograms, v.scan().voxelCount());
  s.features.connectivity26 = connectivity == 26;
  return s;
}

int countAtLeast15(const std::vector<sparse::Pore>& pores, const io::ScanInfo& scan) {
  int n = 0;
  const double voxel = std::cbrt(scan.spacing[0] * scan.spacing[1] * scan.spacing[2]);
  for (const auto& p : pores) n += p.equivalentDiameter / voxel >= 3.0;
  return n;
}

// The candidates (all, no cut) scored against the truth: false alarms at several cuts.
void scoreFalseAlarms(const sparse::PoreSearch& all, const std::vector<sparse::TruthPore>& truth, double floor,
                      Level& level) {
  const sparse::PoreValidation v = sparse::validatePores(truth, all.pores);
  for (std::size_t k = 0; k < kFalseAlarmLevels.size(); ++k) {
    double cut = all.falseAlarms.cutFor(kFalseAlarmLevels[k]);
    if (k == 0) cut = std::max(floor, cut);
    level.predicted[k] += all.falseAlarms.expectedAbove(cut);
    for (std::size_t f = 0; f < all.pores.size(); ++f)
      if (v.matchOfFound[f] < 0 && all.pores[f].significance >= cut) level.counted[k] += 1;
  }
}

void runSeed(io::SliceSource& source, const io::PhantomSource& phantom, const PoreAccuracyBenchArgs& a, int seed,
             Level& level) {
  const auto t0 = std::chrono::steady_clock::now();
  const sparse::Volume v = sparse::ingest(source);
  const sparse::ScanAnalysis an = sparse::analyzeScan(v, sparse::ScanCache(false));
  sparse::PoreSettings s = settingsFor(an, v, a.connectivity);
  s.minSignificance = -1e300;  // every candidate; the derived cut is applied below
  const sparse::PoreSearch all = sparse::searchPores(v, an.stats, s);
  level.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cut = std::max(s.significanceFloor, all.falseAlarms.cutFor(s.expectedFalsePores));
  std::printf("  seed %d: %s; derived cut %.3g\n", seed, all.describe().c_str(), cut);
  std::vector<sparse::TruthPore> truth = truthOf(phantom);
  scoreFalseAlarms(all, truth, s.significanceFloor, level);
  std::vector<sparse::Pore> found;
  for (const auto& p : all.pores)
    if (p.significance >= cut) found.push_back(p);
  // POD: each truth pore a hit or a miss, by its equivalent diameter in voxels.
  const sparse::PoreValidation val = sparse::validatePores(truth, found);
  for (std::size_t t = 0; t < truth.size(); ++t) level.hitMiss.push_back({2 * truth[t].equivalentRadius(), val.matchOfTruth[t] >= 0});
  // CNR of 1.5-voxel pores, from the noise model's material level and sigma.
  const auto& noise = all.settings.pores.noise;
  for (const auto& t : truth)
    if (std::abs(t.equivalentRadius() - 1.5) <= 0.15 && noise.sigma > 0) {
      level.cnrSum += (noise.level - trilinear(v, t.center)) / noise.sigma;
      ++level.cnrCount;
    }
  // Reproducibility: the threshold moved by -5 % and +5 % of the air-material gap.
  const double A = s.levels.peaks[0], M = s.levels.peaks[s.levels.mainMaterial];
  for (int k = 0; k < 3; ++k) {
    std::vector<sparse::Pore> pores = found;
    if (k != 1) {
      sparse::PoreSettings moved = settingsFor(an, v, a.connectivity);
      sparse::setPoreThreshold(moved, moved.features.thresholds[0] + (k - 1) * a.thresholdShift * (M - A));
      moved.relevel = true;  // the surface's fraction of the gap moved, the detection re-levelled as the derived run's
      pores = sparse::searchPores(v, an.stats, moved).pores;
    }
    level.porosity[k] += sparse::partPorosity(all.features, pores, v.scan()).porosityPercent;
    level.count15[k] += countAtLeast15(pores, v.scan());
  }
  const double shift = seed * 1e6;  // seeds apart, so pores of one never match another's
  for (auto& t : truth) t.center[0] += shift;
  for (auto& p : found) p.centroidIndex[0] += shift;
  level.truth.insert(level.truth.end(), truth.begin(), truth.end());
  level.found.insert(level.found.end(), found.begin(), found.end());
}

void printLevel(const Level& l, const PodCurve& pod, int seeds) {
  const sparse::PoreValidation val = sparse::validatePores(l.truth, l.found);
  std::printf("\n### %s (%d seeds, %.1f s of pipeline)\n\nCNR of a 1.5-voxel pore: %.2f (%d pores)\n\n%s\n", l.name.c_str(),
              seeds, l.seconds, l.cnrCount ? l.cnrSum / l.cnrCount : std::nan(""), l.cnrCount, val.table().c_str());
  std::printf("| false pores | derived cut | cut predicting 2 | 5 | 10 |\n| --- | --- | --- | --- | --- |\n");
  std::printf("| predicted (sum over seeds) | %.2f | %.1f | %.1f | %.1f |\n", l.predicted[0], l.predicted[1], l.predicted[2],
              l.predicted[3]);
  std::printf("| counted against the truth | %.0f | %.0f | %.0f | %.0f |\n\n", l.counted[0], l.counted[1], l.counted[2],
              l.counted[3]);
  std::printf("POD (hit/miss against equivalent diameter, logistic in ln a): a90 = %.2f voxels, a90/95 = %.2f voxels "
              "(%d hits, %d misses)\n\n",
              pod.a90, pod.a90_95, pod.hits, pod.misses);
  auto rel = [](double x, double ref) { return ref != 0 ? 100.0 * (x - ref) / ref : 0.0; };
  std::printf("| threshold | porosity %% | change | pores r_eq >= 1.5 | change |\n| --- | --- | --- | --- | --- |\n");
  const char* names[] = {"-5 % of the gap", "derived", "+5 % of the gap"};
  for (int k = 0; k < 3; ++k)
    std::printf("| %s | %.4f | %+.2f %% | %d | %+.2f %% |\n", names[k], l.porosity[k] / seeds, rel(l.porosity[k], l.porosity[1]),
                l.count15[k], rel(l.count15[k], l.count15[1]));
}

void writePlot(const std::vector<Level>& levels, const std::vector<PodCurve>& pods, const std::string& prefix) {
  std::vector<std::pair<std::string, std::vector<HitMiss>>> data;
  std::string csv;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    data.push_back({levels[k].name, levels[k].hitMiss});
    csv += "# " + levels[k].name + "\n" + podCsv(levels[k].hitMiss, pods[k]);
  }
  io::writeFileAtomically(prefix + "_pod.csv", csv);
  io::writePng(prefix + "_pod.png", podPlot(data, pods));
  io::writeFileAtomically(prefix + "_pod_legend.txt", podLegend(data, pods));
}

void benchAnalytic(const PoreAccuracyBenchArgs& a) {
  Level level;
  level.name = "analytic phantom, noise " + std::to_string(static_cast<int>(a.noise));
  for (int seed = 1; seed <= a.seeds; ++seed) {
    io::PhantomOptions o;
    o.dims = {a.dims[0], a.dims[1], a.dims[2]};
    o.seed = static_cast<std::uint64_t>(seed);
    o.noiseSigma = a.noise;
    io::PhantomSource source(o);
    runSeed(source, source, a, seed, level);
  }
  printLevel(level, fitPod(level.hitMiss), a.seeds);
}

}  // namespace

void benchPoreAccuracy(const PoreAccuracyBenchArgs& a) {
  if (a.analytic) return benchAnalytic(a);
  std::vector<Level> levels;
  for (const auto& preset : a.presets) {
    auto ct = io::ctPreset(preset);
    if (!ct) throw io::InputError("--ct-preset", "unknown preset \"" + preset + "\" (low, medium, high)");
    Level level;
    level.name = "CT reconstruction, preset " + preset;
    if (a.photons > 0) {
      ct->photons = a.photons;
      char photons[32];
      std::snprintf(photons, sizeof(photons), ", %g photons", a.photons);
      level.name += photons;
    }
    if (a.views > 0) {
      ct->views = a.views;
      level.name += ", " + std::to_string(a.views) + " views";
    }
    std::printf("%s:\n", level.name.c_str());
    for (int seed = 1; seed <= a.seeds; ++seed) {
      io::PhantomOptions o;
      o.dims = {a.dims[0], a.dims[1], a.dims[2]};
      o.seed = static_cast<std::uint64_t>(seed);
      io::CtPhantomSource source(o, *ct);
      runSeed(source, source.phantom(), a, seed, level);
    }
    levels.push_back(std::move(level));
  }
  std::vector<PodCurve> pods;
  for (const auto& l : levels) pods.push_back(fitPod(l.hitMiss));
  for (std::size_t k = 0; k < levels.size(); ++k) printLevel(levels[k], pods[k], a.seeds);
  if (!a.plot.empty()) writePlot(levels, pods, a.plot);
}

}  // namespace ctvdb::bench
