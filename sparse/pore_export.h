// Writing pores for other tools: a .vdb of standard grids, a CSV table, a JSON report.
//   pore_id       FloatGrid, the pore's id at each of its voxels; background 0
//   feature_size  FloatGrid, 0 untagged, the region's size in voxels, or -1 too big
//   pores         BoolGrid, the pores' voxels
// Each grid has the scan's transform and metadata: units, the thresholds used, ctvdb_version.
#pragma once
#include <string>
#include <vector>

#include "sparse/feature_size.h"
#include "sparse/pore_defaults.h"
#include "sparse/pores.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

void writePoresVdb(const Volume& volume, const FeatureSize& features, const std::vector<Pore>& pores,
                   const PoreSettings& settings, const std::string& path, io::Interrupter* progress = nullptr);

// The CSV's header row names the columns; README.md explains them.
std::string poresCsvHeader();
void writePoresCsv(const Volume& volume, const std::vector<Pore>& pores, const std::string& path);
void writePoresJson(const Volume& volume, const std::vector<Pore>& pores, const PoreSettings& settings,
                    const std::string& path);

}  // namespace ctvdb::sparse
