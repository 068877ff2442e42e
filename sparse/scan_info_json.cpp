#include "sparse/scan_info_json.h"

#include <filesystem>

#include "sparse/lod_cache.h"
#include "sparse/lod_level.h"

namespace ctvdb::sparse {

bool lodLevelCached(const Volume& v, const ScanCache& cache, int level) {
  if (level == 0) return true;
  if (!cache.enabled()) return false;
  std::error_code ec;
  for (const auto& p : lodCachePaths(v, level))
    if (std::filesystem::is_regular_file(p, ec)) return true;
  return false;
}

nlohmann::json lodLevelsJson(const Volume& v, const ScanCache& cache) {
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : lodLevels(v.scan().dims))
    levels.push_back({{"level", l.level},
                      {"dims", {l.dims[0], l.dims[1], l.dims[2]}},
                      {"bricks_32", l.bricks},
                      {"cached", lodLevelCached(v, cache, l.level)}});
  return levels;
}

nlohmann::json sourceJson(const io::SourceMetadata& source, bool showPersonal) {
  nlohmann::json j = nlohmann::json::object();
  std::vector<std::string> hidden;
  for (const auto& f : source.fields) {
    if (f.personal && !showPersonal) hidden.push_back(f.key);
    else j[f.key] = f.value;
  }
  if (!hidden.empty()) j["hidden_personal_fields"] = hidden;
  return j;
}

nlohmann::json scanInfoJson(const Volume& v, bool showPersonal) {
  const auto& info = v.info();
  const auto& s = info.scan;
  nlohmann::json j;
  j["path"] = info.sourcePath;
  j["format"] = info.sourceFormat;
  j["dims"] = {s.dims[0], s.dims[1], s.dims[2]};
  j["type"] = io::toString(s.type);
  j["stored_as"] = toString(info.storage);
  j["offset"] = info.offset;
  j["spacing"] = {s.spacing[0], s.spacing[1], s.spacing[2]};
  j["origin"] = {s.origin[0], s.origin[1], s.origin[2]};
  j["units"] = s.units;
  if (!s.subvolume.empty()) j["subvolume"] = s.subvolume;
  j["source"] = sourceJson(s.source, showPersonal);
  j["min"] = info.minValue;
  j["max"] = info.maxValue;
  j["background"] = v.background();
  j["blocks"] = v.blockCount();
  j["leaves"] = v.leafCount();
  j["tile_blocks"] = v.tileBlockCount();
  j["active_leaves"] = v.leafCount() + v.tileBlockCount();
  j["memory_bytes"] = v.memoryBytes();
  j["dense_bytes"] = v.denseBytes();
  j["lossy"] = v.lossy();
  if (info.airBelow) j["air_below"] = *info.airBelow;
  j["quantized"] = info.quantizationError.has_value();
  if (info.quantizationError) {
    j["quantization_error"] = *info.quantizationError;
    j["quantization_step"] = info.scale;
  }
  return j;
}

}  // namespace ctvdb::sparse
