#include "sparse/pore_null.h"

#include <cmath>

#include "sparse/candidate_set.h"

namespace ctvdb::sparse {
namespace {

CandidateLevels baseLevels(const PoreOptions& options, const FeatureSize& features) {
  CandidateLevels levels;
  levels.isoFraction = options.detectionIsoFraction;
  levels.sigma = options.noiseSigma > 0 ? options.noiseSigma : 1e-6 * std::abs(options.materialLevel - options.airLevel);
  levels.connectivity26 = features.options().connectivity26;
  return levels;
}

// The level (in sigma) that Gaussian noise reaches in none of `samples` independent samples but
// with chance 0.001, plus one sigma: the deepest voxel noise leaves (samples = voxels), or the
// excursion beyond a candidate's least significance that a noise cluster reaches (samples =
// voxels / the correlation volume).
double noiseLimit(double samples) {
  const double p = 1e-3 / std::max(samples, 1.0);
  double lo = 0, hi = 40;  // Q(x) = p by bisection
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) + 1.0;
}

// nearSurface: keep the clusters with the boundary within two voxels (the specks: the mirror of
// pore candidates at the surface), or those without (bright clusters: the mirror of candidates
// in the bulk), so each candidate has one mirror.
std::vector<double> noiseSignificances(const std::vector<MeasuredCandidate>& measured, double depthLimit,
                                       double significanceLimit, bool nearSurface, std::int64_t& structures) {
  std::vector<double> z;
  for (const auto& m : measured) {
    if (!m.measure.present || m.measure.nearBoundary != nearSurface) continue;
    if (m.measure.depth > depthLimit || m.measure.significance > significanceLimit) ++structures;
    else z.push_back(m.measure.significance);
  }
  return z;
}

}  // namespace

std::vector<double> NullSample::all() const {
  std::vector<double> z = brightSignificance;
  z.insert(z.end(), speckSignificance.begin(), speckSignificance.end());
  return z;
}

NullSample measureNull(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats, const PoreSettings& settings,
                       const FeatureSize& features, const PoreOptions& options, io::Interrupter* progress) {
  NullSample out;
  // The material level the bright clusters mirror about: the noise model's (the mean of
  // homogeneous blocks) where it measured one, not the histogram's peak, which blur biases.
  const double M = options.noise.measuredBlocks > 0 ? options.noise.level : settings.levels.peaks[settings.levels.mainMaterial];
  const double T = settings.features.thresholds[0];
  const double A = options.airLevel;

  // Bright clusters in the material: a labelling at the mirrored threshold.
  FeatureSizeOptions mirrored = settings.features;
  mirrored.thresholds = {2.0 * M - T};
  mirrored.histogram = false;
  const FeatureSize bright = computeFeatureSize(chunks, plan, stats, mirrored, progress);
  CandidateSet brights;
  brights.kind = CandidateKind::Bright;
  brights.labels = &bright;
  brights.pores = &features;
  brights.orientOffset = 2.0 * M;
  brights.orientSign = -1.0;
  for (std::size_t r = 0; r < bright.regions().size(); ++r)
    if (bright.regions()[r].materialClass == 1 && !bright.regions()[r].touchesBorder &&
        bright.tag(static_cast<std::uint32_t>(r)) > 0.0f)
      brights.regions.push_back(static_cast<std::uint32_t>(r));
  CandidateLevels levels = baseLevels(options, features);
  levels.gasFallback = A;
  levels.gasMirror = A - 2.0 * M;  // oriented values 2M - v: the air level mirrored about the local background
  levels.materialFallback = M;
  if (progress) progress->start("Measuring the noise null (bright clusters)");
  out.brightCandidates = static_cast<std::int64_t>(brights.regions.size());
  const double voxels = static_cast<double>(chunks.header().scan().voxelCount());
  out.maxNoiseDepth = noiseLimit(voxels);
  // Every voxel of a candidate lies at least delta = (M - T) / sigma below the material, so even
  // the smallest noise cluster (k voxels, k / V_c independent samples) starts at delta sqrt(k /
  // V_c); noise reaches the Gaussian excursion of the scan's independent samples beyond that.
  const double vc = std::max(1.0, options.noise.correlationVolume);
  const double delta = options.noise.sigma > 0 ? std::max(0.0, (M - T) / options.noise.sigma) : 0.0;
  out.maxNoiseSignificance =
      noiseLimit(voxels / vc) + delta * std::sqrt(static_cast<double>(settings.features.minSize) / vc);
  out.brightSignificance = noiseSignificances(measureCandidates(chunks, plan, brights, levels, options.noise, progress),
                                              out.maxNoiseDepth, out.maxNoiseSignificance, false, out.structures);

  // Specks of material in the outside air near the part.
  CandidateSet specks;
  specks.kind = CandidateKind::Speck;
  specks.labels = specks.pores = &features;
  specks.orientOffset = 2.0 * T;
  specks.orientSign = -1.0;
  for (std::size_t r = 0; r < features.regions().size(); ++r)
    if (features.regions()[r].materialClass >= 1 && !features.regions()[r].touchesBorder &&
        features.tag(static_cast<std::uint32_t>(r)) > 0.0f)
      specks.regions.push_back(static_cast<std::uint32_t>(r));
  levels.gasMirror = std::nan("");
  levels.gasFallback = 2.0 * T - settings.levels.peaks[settings.levels.mainMaterial];
  levels.materialFallback = std::nan("");  // a speck with no outside air around it is no speck
  if (progress) progress->start("Measuring the noise null (surface specks)");
  out.speckCandidates = static_cast<std::int64_t>(specks.regions.size());
  out.speckSignificance = noiseSignificances(measureCandidates(chunks, plan, specks, levels, options.noise, progress),
                                             out.maxNoiseDepth, out.maxNoiseSignificance, true, out.structures);
  if (progress) progress->end();
  return out;
}

}  // namespace ctvdb::sparse
