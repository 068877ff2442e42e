// Levels of detail (sparse/lod_level.h) in the analysis cache: level L of a scan is stored as
// ctvdb's own .vdb next to the cache file, SCAN.ctvdb-cache.lodL-KEY.vdb (KEY: the scan's content
// hash in hex, so a changed scan never reads a stale level), or in the user's cache folder where
// the scan's folder is read-only. Only this API reads and writes them; a level that is missing,
// does not match (dims, storage type) or is corrupt is not loaded. Writes are atomic; a level
// that cannot be written is a warning, never an error.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "sparse/scan_cache.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

// The places level `level` of `volume` is looked for, in order.
std::vector<std::string> lodCachePaths(const Volume& volume, int level);
std::optional<Volume> loadLodLevel(const ScanCache& cache, const Volume& volume, int level);
// Returns the path written, or empty.
std::string storeLodLevel(const ScanCache& cache, const Volume& volume, int level, const Volume& lod);
// Levels 1, 2, ... as long as each is in the cache.
std::vector<Volume> loadLodLevels(const ScanCache& cache, const Volume& volume);

}  // namespace ctvdb::sparse
