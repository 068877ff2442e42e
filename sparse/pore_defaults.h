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
  // Whether searchPores may re-level the material, the pore threshold and the candidates' minimum
  // from the noise model (relevelFromNoise); false once a threshold or a minimum is given.
  bool relevel = true;
  std::string relevelled;  // what relevelFromNoise changed, for the log; "" when nothing
};

// Candidates: regions below the pore threshold (midway between air and the main material) of
// at least minSize voxels, the smallest k with N * p^k * 6^(k-1) < 10^4, N the voxel count and p
// the chance that independent noise pushes a material voxel below the threshold: a bound on the
// work of measuring noise clusters, not the cut (reconstructed CT noise is correlated, so that
// estimate is far too low; the significance cut decides). maxSize: 10240 voxels or 0.1 % of the
// scan, whichever is larger.
PoreSettings derivePoreSettings(const Histograms& histograms, std::int64_t voxelCount);

// Where the noise is so strong that the noise model chose its blocks by their means
// (NoiseModel::blocksByMean), the histogram's material peak can lie far off the material's
// level: the air's flank moves it (3400 above it at 60 views of the CT phantom, whose gap is
// 13000; 3000 below it in a 256 x 256 x 192 one, whose thick walls cup). There, when the blocks'
// mean lies more than 10 % of the gap from the peak, the material level becomes that mean, the
// pore threshold midway between it and the air; and there the candidates' minimum is derived
// again with the measured sigma (the histogram's, off the peak's half width, is 20 % high in such
// a thick part). Nothing changes elsewhere, or when `relevel` is false.
void relevelFromNoise(PoreSettings& settings, const NoiseModel& noise, std::int64_t voxelCount);

// --threshold: the pores' surface, as its fraction of the way from the gas level to the local
// material level, (T - air) / (material - air); each pore's voxels, volume and shape are measured
// at that local threshold. The candidates stay those of the derived threshold, and each is judged
// (its significance) at the derived local threshold, where the empirical null is measured too
// (PoreOptions::detectionIsoFraction): what counts as a pore is the detection's, only its surface
// follows the threshold. When the threshold also moved the candidates, the noisiest simulated
// level's derived cut rose with the noise it let in; when it also moved the judgement, its count
// moved by -4.8 % / -5.7 % at -5 % / +5 % of the gap (README: Validation).
// Also turns off relevelFromNoise: the threshold is given against these levels.
void setPoreThreshold(PoreSettings& settings, double threshold);

// --min-pore-voxels: the candidates' minimum, kept as given (relevelFromNoise turned off).
void setMinPoreVoxels(PoreSettings& settings, std::int64_t voxels);

}  // namespace ctvdb::sparse
