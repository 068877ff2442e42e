#include "sparse/lod_cache.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "sparse/lod_level.h"
#include "sparse/vdb_file.h"

namespace ctvdb::sparse {

std::vector<std::string> lodCachePaths(const Volume& volume, int level) {
  char suffix[48];
  std::snprintf(suffix, sizeof(suffix), ".lod%d-%016llx.vdb", level,
                static_cast<unsigned long long>(volume.info().contentHash));
  return {ScanCache::besidePath(volume) + suffix, ScanCache::userPath(volume) + suffix};
}

std::optional<Volume> loadLodLevel(const ScanCache& cache, const Volume& volume, int level) {
  if (!cache.enabled() || volume.info().sourcePath.empty() || level < 1) return std::nullopt;
  for (const std::string& path : lodCachePaths(volume, level)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    try {
      Volume lod = readVolumeVdb(path);
      if (lod.scan().dims == lodDims(volume.scan().dims, level) && lod.info().storage == volume.info().storage) return lod;
    } catch (const std::exception&) {
      // Corrupt or foreign: rebuilt by whoever needs it.
    }
  }
  return std::nullopt;
}

std::string storeLodLevel(const ScanCache& cache, const Volume& volume, int level, const Volume& lod) {
  if (!cache.enabled() || volume.info().sourcePath.empty() || level < 1) return {};
  for (const std::string& path : lodCachePaths(volume, level)) {
    try {
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
      writeVolumeVdb(lod, path, false);
      return path;
    } catch (const std::exception&) {
      // Read-only folder or full disk: try the next place.
    }
  }
  std::fprintf(stderr, "warning: could not write level %d of %s to the cache\n", level, volume.info().sourcePath.c_str());
  return {};
}

std::vector<Volume> loadLodLevels(const ScanCache& cache, const Volume& volume) {
  std::vector<Volume> levels;
  for (int l = 1;; ++l) {
    auto lod = loadLodLevel(cache, volume, l);
    if (!lod) break;
    levels.push_back(std::move(*lod));
    if (levels.back().scan().dims == std::array<std::int64_t, 3>{1, 1, 1}) break;
  }
  return levels;
}

}  // namespace ctvdb::sparse
