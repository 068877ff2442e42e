// Writing pores for other tools: a .vdb of standard grids, a CSV table, a JSON report.
//   pore_id       FloatGrid, the pore's id at each of its voxels; background 0
//   feature_size  FloatGrid, 0 untagged, the region's size in voxels, or -1 too big
//   pores         BoolGrid, the pores' voxels
// Each grid has the scan's transform and metadata: units, the thresholds used, ctvdb_version.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "sparse/feature_size.h"
#include "sparse/pore_defaults.h"
#include "sparse/pore_search.h"
#include "sparse/pores.h"
#include "sparse/porosity.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

void writePoresVdb(const Volume& volume, const FeatureSize& features, const std::vector<Pore>& pores,
                   const PoreSettings& settings, const std::string& path, io::Interrupter* progress = nullptr);
// The same file; the pores' voxel lists are let go of once the pore_id grid holds them (for a
// last use of them: out of core, 12 bytes a pore voxel less beside the feature-size grid). The
// pores are otherwise left as they were.
void writePoresVdb(const Volume& volume, const FeatureSize& features, std::vector<Pore>&& pores,
                   const PoreSettings& settings, const std::string& path, io::Interrupter* progress = nullptr);

// The CSV's header row names the columns (sparse/pore_columns.h); README.md explains them.
void writePoresCsv(const Volume& volume, const std::vector<Pore>& pores, const std::string& path);
// The JSON: the settings used (derived and given), the noise model, the empirical null and the
// cut, the porosity of the part and of each region, the size distribution, and the pores.
struct PoreSummary {
  RegionPorosity part;
  std::vector<RegionPorosity> regions;
  std::vector<SizeClass> distribution;
};
PoreSummary summarizePores(const PoreSearch& search, const io::ScanInfo& scan,
                           const std::vector<RegionOfInterest>& regions);
void writePoresJson(const Volume& volume, const PoreSearch& search, const PoreSummary& summary, const std::string& path);
// The JSON's parts, for the Python bindings too: "settings", "significance", a porosity entry
// ("porosity" and each of "regions") and "distribution".
nlohmann::json poreSettingsJson(const PoreSearch& search);
nlohmann::json poreSignificanceJson(const PoreSearch& search);
nlohmann::json porosityJson(const RegionPorosity& region);
nlohmann::json sizeDistributionJson(const std::vector<SizeClass>& classes);

}  // namespace ctvdb::sparse
