#include "sparse/pore_defaults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ctvdb::sparse {
namespace {

constexpr double kCandidateBudget = 1e4;  // expected independent-noise clusters worth measuring

}  // namespace

PoreSettings derivePoreSettings(const Histograms& histograms, std::int64_t voxelCount) {
  PoreSettings s;
  s.levels = findMaterialLevels(histograms);
  s.features.thresholds = s.levels.thresholds;
  // Pores are the air-like class, below thresholds[0]; the material next above it is peaks[1].
  const double M = s.levels.peaks[1];
  const double T = s.levels.thresholds[0];
  const double sigma = std::max(s.levels.noiseSigma, 1e-12);
  const double p = 0.5 * std::erfc((M - T) / (sigma * std::sqrt(2.0)));
  const double n = static_cast<double>(voxelCount);
  std::int64_t k = 1;
  // log of N p^k 6^(k-1), to stay finite when p is tiny
  auto logClusters = [&](std::int64_t kk) {
    return std::log(n) + kk * std::log(std::max(p, 1e-300)) + (kk - 1) * std::log(6.0);
  };
  while (k < 64 && logClusters(k) >= std::log(kCandidateBudget)) ++k;
  s.features.minSize = k;
  s.features.maxSize = std::max<std::int64_t>(10240, voxelCount / 1000);
  s.pores.airLevel = s.levels.peaks[0];
  s.pores.materialLevel = s.levels.peaks[s.levels.mainMaterial];
  s.pores.noiseSigma = s.levels.noiseSigma;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "materials: %s; pore threshold %.6g (midway between air %.6g and material %.6g); "
                "candidates of at least %lld voxels, at most %lld voxels",
                s.levels.describe().c_str(), T, s.levels.peaks[0], M, static_cast<long long>(s.features.minSize),
                static_cast<long long>(s.features.maxSize));
  s.explanation = buf;
  return s;
}

void setPoreThreshold(PoreSettings& s, double threshold) {
  const double A = s.levels.peaks[0], M = s.levels.peaks[s.levels.mainMaterial];
  if (M > A) s.pores.isoFraction = std::clamp((threshold - A) / (M - A), 0.02, 0.98);
}

}  // namespace ctvdb::sparse
