// What `ctvdb info --json` prints about a scan, as one JSON object: the scan (path, format, dims,
// type, spacing, origin, value range), the tree (blocks, leaves, tiles, memory) and the GL levels
// of detail with whether each is in the analysis cache. The CLI prints it; the Python bindings
// hand it to Scan.info. No OpenVDB here.
#pragma once
#include <nlohmann/json.hpp>

#include "sparse/scan_cache.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

// The keys of the scan and the tree, without "levels". "source" holds what the scanner's
// software recorded (io/source_metadata.h); personal fields only with showPersonal (their keys are
// listed under "source"/"hidden_personal_fields" otherwise). "subvolume" says how --crop and
// --downsample cut the voxels from the file.
nlohmann::json scanInfoJson(const Volume& volume, bool showPersonal = false);
// The "source" object alone.
nlohmann::json sourceJson(const io::SourceMetadata& source, bool showPersonal);
// The "levels" array: level, dims, bricks_32, cached.
nlohmann::json lodLevelsJson(const Volume& volume, const ScanCache& cache);
// Whether coarser level `level` is in the cache (level 0 is the scan itself: always true).
bool lodLevelCached(const Volume& volume, const ScanCache& cache, int level);

}  // namespace ctvdb::sparse
