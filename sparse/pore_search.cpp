#include "sparse/pore_search.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>

namespace ctvdb::sparse {
namespace {

// The lower labelling's threshold for pores joined to the outside air (sparse/pores.h), as a
// fraction of the way from air to material: ISO-25 keeps a blurred wall of about one edge sigma.
constexpr double kPocketLevel = 0.25;

}  // namespace

std::string PoreSearch::describe() const {
  const NoiseModel& n = settings.pores.noise;
  char buf[768];
  std::snprintf(buf, sizeof(buf),
                "noise: sigma %.4g from %lld homogeneous blocks%s, correlation %.2f/%.2f/%.2f (lag 1 x/y/z), "
                "%.2f voxels per independent sample; null: %zu bright clusters, %zu surface specks (%lld deeper than "
                "%.2g sigma or more significant than %.2g left out as structure); "
                "%lld candidates; significance cut %.3g sigma (%s); expected false pores: %.2g",
                n.sigma, static_cast<long long>(n.measuredBlocks),
                n.blocksByMean ? " (chosen by their means: the noise crosses the ISO levels)" : "",
                n.autocorrelation[0][1], n.autocorrelation[1][1],
                n.autocorrelation[2][1], n.correlationVolume, null.brightSignificance.size(),
                null.speckSignificance.size(), static_cast<long long>(null.structures), null.maxNoiseDepth,
                null.maxNoiseSignificance,
                static_cast<long long>(candidates), minSignificance,
                minSignificanceDerived ? "derived" : "given", expectedFalsePores);
  return settings.relevelled.empty() ? std::string(buf) : settings.relevelled + "\n" + buf;
}

PoreSearch searchPores(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats, PoreSettings settings,
                       io::Interrupter* progress) {
  PoreSearch out;
  auto t0 = std::chrono::steady_clock::now();
  auto stage = [&](const char* name) {
    const auto t1 = std::chrono::steady_clock::now();
    out.stageSeconds.emplace_back(name, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
  };
  PoreOptions& options = settings.pores;
  options.noise = measureNoise(chunks, plan, stats, settings.levels, progress);
  relevelFromNoise(settings, options.noise, chunks.header().scan().voxelCount());
  stage("noise");
  if (options.noise.sigma > 0) options.noiseSigma = options.noise.sigma;
  options.minSignificance = -std::numeric_limits<double>::infinity();
  // Shapes only where the cut may land: the derived cut is never below the floor.
  options.shapeFrom = settings.minSignificance ? std::min(*settings.minSignificance, settings.significanceFloor)
                                               : settings.significanceFloor;
  out.features = computeFeatureSize(chunks, plan, stats, settings.features, progress);
  stage("feature size");
  FeatureSizeOptions lowerOptions = settings.features;
  const double A = settings.levels.peaks[0], M = settings.levels.peaks[settings.levels.mainMaterial];
  lowerOptions.thresholds = {A + kPocketLevel * (M - A)};
  lowerOptions.histogram = false;
  std::vector<Pore> candidates;
  {  // the lower labelling serves the pockets only: freed before the null labels the scan again
    const FeatureSize lower = computeFeatureSize(chunks, plan, stats, lowerOptions, progress);
    stage("feature size, lower threshold");
    candidates = findPores(chunks, plan, out.features, options, progress, &lower);
    stage("candidates");
  }
  stage("lower labelling let go of");
  out.candidates = static_cast<std::int64_t>(candidates.size());
  out.null = measureNull(chunks, plan, stats, settings, out.features, options, progress);
  stage("null");
  out.falseAlarms = FalseAlarmModel(out.null.all());
  out.minSignificanceDerived = !settings.minSignificance;
  out.minSignificance = settings.minSignificance
                            ? *settings.minSignificance
                            : std::max(settings.significanceFloor, out.falseAlarms.cutFor(settings.expectedFalsePores));
  out.expectedFalsePores = out.falseAlarms.expectedAbove(out.minSignificance);
  for (auto& p : candidates) {
    if (!(p.significance >= out.minSignificance)) continue;
    p.probability = out.falseAlarms.probability(p.significance);
    out.pores.push_back(std::move(p));
    out.pores.back().id = static_cast<int>(out.pores.size());
  }
  stage("the cut");
  options.minSignificance = out.minSignificance;
  out.settings = std::move(settings);
  return out;
}

PoreSearch searchPores(const Volume& volume, const LeafStats& stats, PoreSettings settings, io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return searchPores(*chunks, wholeScanPlan(volume.info()), stats, std::move(settings), progress);
}

}  // namespace ctvdb::sparse
