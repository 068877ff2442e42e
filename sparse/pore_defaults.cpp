#include "sparse/pore_defaults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ctvdb::sparse {
namespace {

constexpr double kCandidateBudget = 1e4;  // expected independent-noise clusters worth measuring

// The smallest k with N p^k 6^(k-1) < the candidate budget (at most 64), p the chance that
// noise of sigma pushes a voxel of material M below T.
std::int64_t minCandidateVoxels(double M, double T, double sigma, std::int64_t voxelCount) {
  const double p = 0.5 * std::erfc((M - T) / (std::max(sigma, 1e-12) * std::sqrt(2.0)));
  const double n = static_cast<double>(voxelCount);
  std::int64_t k = 1;
  // log of N p^k 6^(k-1), to stay finite when p is tiny
  auto logClusters = [&](std::int64_t kk) {
    return std::log(n) + kk * std::log(std::max(p, 1e-300)) + (kk - 1) * std::log(6.0);
  };
  while (k < 64 && logClusters(k) >= std::log(kCandidateBudget)) ++k;
  return k;
}

}  // namespace

PoreSettings derivePoreSettings(const Histograms& histograms, std::int64_t voxelCount) {
  PoreSettings s;
  s.levels = findMaterialLevels(histograms);
  s.features.thresholds = s.levels.thresholds;
  // Pores are the air-like class, below thresholds[0]; the material next above it is peaks[1].
  const double M = s.levels.peaks[1];
  const double T = s.levels.thresholds[0];
  const std::int64_t k = minCandidateVoxels(M, T, s.levels.noiseSigma, voxelCount);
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
  s.relevel = false;
}

void setMinPoreVoxels(PoreSettings& s, std::int64_t voxels) {
  s.features.minSize = voxels;
  s.relevel = false;
}

void relevelFromNoise(PoreSettings& s, const NoiseModel& noise, std::int64_t voxelCount) {
  const int main = s.levels.mainMaterial;
  const double A = s.levels.peaks[0], M = s.levels.peaks[main];
  if (!s.relevel || !noise.blocksByMean || noise.measuredBlocks == 0 || !(M > A)) return;
  const bool moveLevel = std::abs(noise.level - M) > 0.1 * (M - A) && noise.level > A;
  if (moveLevel) {
    s.levels.peaks[main] = noise.level;
    for (int i : {main - 1, main})  // the thresholds either side of the main material
      if (i >= 0 && i < static_cast<int>(s.levels.thresholds.size()) && i + 1 < static_cast<int>(s.levels.peaks.size()))
        s.levels.thresholds[i] = s.features.thresholds[i] = 0.5 * (s.levels.peaks[i] + s.levels.peaks[i + 1]);
    s.pores.materialLevel = noise.level;
  }
  const double T = s.levels.thresholds[main - 1];
  const std::int64_t k = minCandidateVoxels(s.levels.peaks[main], T, noise.sigma, voxelCount);
  if (!moveLevel && k == s.features.minSize) return;
  s.features.minSize = k;
  s.features.maxSize = std::max(s.features.maxSize, k);
  char buf[320];
  if (moveLevel)
    std::snprintf(buf, sizeof(buf),
                  "re-levelled from the noise model (the histogram's peak %.6g lies off the material at this noise): "
                  "material %.6g, pore threshold %.6g, candidates of at least %lld voxels",
                  M, noise.level, T, static_cast<long long>(k));
  else
    std::snprintf(buf, sizeof(buf),
                  "re-levelled from the noise model (sigma %.4g measured, %.4g from the histogram): candidates of at "
                  "least %lld voxels",
                  noise.sigma, s.levels.noiseSigma, static_cast<long long>(k));
  s.relevelled = buf;
}

}  // namespace ctvdb::sparse
