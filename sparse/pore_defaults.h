// Default thresholds for feature size and pores, derived from the scan's own histogram (its
// material peaks and noise), so scans never seen before work without hand tuning.
#pragma once
#include <optional>
#include <string>

#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/material_levels.h"
#include "sparse/pores.h"

namespace ctvdb::sparse {

struct PoreSettings {
  MaterialLevels levels;
  FeatureSizeOptions features;
  PoreOptions pores;
  // The significance cut: given, or derived so that the expected number of false pores in the
  // whole scan (sparse/false_alarms.h) is at most expectedFalsePores, and never below the floor.
  std::optional<double> minSignificance;
  double expectedFalsePores = 0.5;
  double significanceFloor = 3.0;
  std::string explanation;  // how each default was chosen, for the log
};

// Candidates: regions below the pore threshold (midway between air and the main material) of
// at least minSize voxels, the smallest k with N * p^k * 6^(k-1) < 10^4, N the voxel count and p
// the chance that independent noise pushes a material voxel below the threshold: a bound on the
// work of measuring noise clusters, not the cut (reconstructed CT noise is correlated, so that
// estimate is far too low; the significance cut decides). maxSize: 10240 voxels or 0.1 % of the
// scan, whichever is larger.
PoreSettings derivePoreSettings(const Histograms& histograms, std::int64_t voxelCount);

// --threshold: the pores' surface, as its fraction of the way from the gas level to the local
// material level, (T - air) / (material - air); each pore's voxels, volume and shape are measured
// at that local threshold. The candidates stay those of the derived threshold, and each is judged
// (its significance) at the derived local threshold, where the empirical null is measured too
// (PoreOptions::detectionIsoFraction): what counts as a pore is the detection's, only its surface
// follows the threshold. When the threshold also moved the candidates, the noisiest simulated
// level's derived cut rose with the noise it let in; when it also moved the judgement, its count
// moved by -4.8 % / -5.7 % at -5 % / +5 % of the gap (README: Validation).
void setPoreThreshold(PoreSettings& settings, double threshold);

}  // namespace ctvdb::sparse
