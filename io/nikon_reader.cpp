#include "io/nikon_reader.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "io/header_text.h"
#include "io/ini_keys.h"
#include "io/input_error.h"
#include "io/raw_reader.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

const std::string& required(const std::string& path, const ini::Keys& k, const char* key, const char* shown) {
  const std::string* v = ini::findAnySection(k, key);
  if (!v) throw InputError(path, std::string("missing ") + shown + " (not a Nikon X-Tek header?)");
  return *v;
}

std::string dataFile(const std::string& path, const ini::Keys& k) {
  const fs::path dir = fs::path(path).parent_path();
  std::vector<fs::path> candidates;
  for (const char* key : {"volumename", "name"})
    if (const std::string* n = ini::findAnySection(k, key); n && !n->empty()) {
      std::string name = *n;
      std::replace(name.begin(), name.end(), '\\', '/');
      const fs::path p = fs::path(name).filename();
      candidates.push_back(dir / p);
      if (p.extension().empty()) candidates.push_back(dir / fs::path(p.string() + ".vol"));
    }
  for (const char* ext : {".vol", ".raw"}) candidates.push_back(dir / fs::path(fs::path(path).stem().string() + ext));
  std::error_code ec;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.string();
  throw InputError(path, "no data file: looked for " + candidates.front().string() +
                             (candidates.size() > 1 ? " and " + std::to_string(candidates.size() - 1) + " more" : ""));
}

std::optional<VoxelType> statedType(const std::string& path, const ini::Keys& k) {
  for (const char* key : {"datatype", "volumedatatype", "outputdatatype"})
    if (const std::string* t = ini::findAnySection(k, key)) {
      const auto type = parseVoxelType(header::toLower(*t));
      if (!type) throw InputError(path, std::string(key) + " " + *t + " is not supported (uint8, int16, uint16, float32)");
      return type;
    }
  if (const std::string* b = ini::findAnySection(k, "bitspervoxel")) {
    const auto bits = ini::integer(path, "BitsPerVoxel", *b);
    if (bits == 8) return VoxelType::UInt8;
    if (bits == 16) return VoxelType::UInt16;
    if (bits == 32) return VoxelType::Float32;
    throw InputError(path, "BitsPerVoxel " + *b + " is not supported (8, 16 or 32)");
  }
  return std::nullopt;
}

// float32, uint16 or uint8, whichever the data file's size fits.
VoxelType typeFromSize(const std::string& path, const std::string& data, const ScanInfo& info) {
  const std::int64_t size = header::fileSize(data), voxels = info.voxelCount();
  for (const VoxelType t : {VoxelType::Float32, VoxelType::UInt16, VoxelType::UInt8})
    if (size == voxels * static_cast<std::int64_t>(bytesPerVoxel(t))) return t;
  throw InputError(path, "data file " + fs::path(data).filename().string() + " holds " + std::to_string(size) +
                             " bytes: not " + dimsString(info.dims) + " voxels of 1, 2 or 4 bytes (truncated?)");
}

void keepMetadata(const ini::Keys& k, ScanInfo* info) {
  static const std::pair<const char*, const char*> kept[] = {
      {"xraykv", "voltage_kv"}, {"xrayua", "current_ua"}, {"projections", "projections"},
      {"srctoobject", "sod_mm"}, {"srctodetector", "sdd_mm"}, {"filter_material", "filter"},
      {"filter_thicknessmm", "filter_mm"}, {"name", "name"}, {"datetime", "date"}, {"scandate", "date"},
      {"offsetx", "offset_x"}, {"offsety", "offset_y"}, {"offsetz", "offset_z"}};
  for (const auto& [from, to] : kept)
    if (const std::string* v = ini::findAnySection(k, from)) info->source.set(to, *v);
  info->source.set("manufacturer", "Nikon Metrology");
}

}  // namespace

SliceSourcePtr openNikon(const std::string& path, std::optional<Endian> endian) {
  const ini::Keys k = ini::parseKeys(ini::readHeaderText(path, "Nikon X-Tek"));
  ScanInfo info;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const std::string n = std::string("voxels") + axes[a], s = std::string("voxelsize") + axes[a];
    const std::string shown = "Voxels" + std::string(1, static_cast<char>('X' + a));
    info.dims[a] = ini::integer(path, shown, required(path, k, n.c_str(), shown.c_str()));
    if (const std::string* v = ini::findAnySection(k, s)) info.spacing[a] = ini::number(path, "VoxelSize", *v);
    else if (const std::string* v1 = ini::findAnySection(k, "voxelsize")) info.spacing[a] = ini::number(path, "VoxelSize", *v1);
  }
  if (const std::string* u = ini::findAnySection(k, "units"); u && !u->empty()) info.units = header::trim(*u);
  info.type = VoxelType::Float32;  // the widest it may be: validated, voxels x 4 bytes cannot overflow
  validateScanInfo(path, info);
  const std::string data = dataFile(path, k);
  const auto stated = statedType(path, k);
  info.type = stated ? *stated : typeFromSize(path, data, info);
  keepMetadata(k, &info);
  return openRawData(data, info, 0, endian.value_or(Endian::Little), /*exactSize=*/true, path);
}

}  // namespace ctvdb::io
