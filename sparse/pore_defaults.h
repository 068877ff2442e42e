// Default thresholds for feature size and pores, derived from the scan's own histogram (its
// material peaks and noise), so scans never seen before work without hand tuning.
#pragma once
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
  std::string explanation;  // how each default was chosen, for the log
};

// minSize: the smallest k with N * p^k * 6^(k-1) < 0.01, where p is the chance that noise pushes a
// material voxel below the pore threshold and N the voxel count (the expected number of k-voxel
// noise clusters). maxSize: 10240 voxels or 0.1 % of the scan, whichever is larger.
PoreSettings derivePoreSettings(const Histograms& histograms, std::int64_t voxelCount);

}  // namespace ctvdb::sparse
