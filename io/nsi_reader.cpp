#include "io/nsi_reader.h"

#include <array>
#include <sstream>
#include <vector>

#include "io/header_text.h"
#include "io/ini_keys.h"
#include "io/input_error.h"
#include "io/raw_reader.h"
#include "io/zlib_stream.h"

namespace ctvdb::io {
namespace {

struct NsiHeader {
  std::vector<std::int64_t> voxels;      // as written: NSI's order
  std::vector<double> min, max;          // <Location> box, same order
  std::vector<std::string> files;        // <Files>: <Name> lines
  std::vector<std::int64_t> slices;      // their <NbSlices>
  int bitDepth = 32;
  SourceMetadata source;
};

// "<Tag> value" -> {"tag", "value"}; {"", ""} for other lines.
std::pair<std::string, std::string> tagged(const std::string& line) {
  const std::string t = header::trim(line);
  if (t.size() < 3 || t[0] != '<') return {"", ""};
  const auto close = t.find('>');
  if (close == std::string::npos) return {"", ""};
  return {header::toLower(t.substr(1, close - 1)), header::trim(t.substr(close + 1))};
}

std::vector<double> three(const std::string& path, const std::string& tag, const std::string& value) {
  return header::parseDoubles(path, "<" + tag + ">", value, 3);
}

void record(NsiHeader* h, const std::string& tag, const std::string& value) {
  static const std::pair<const char*, const char*> kept[] = {
      {"project name", "project"},      {"creation date", "date"},          {"kv", "voltage_kv"},
      {"ma", "current_ma"},             {"source to detector distance", "sdd_mm"},
      {"source to table distance", "sod_mm"}, {"number of projections", "projections"}};
  for (const auto& [from, to] : kept)
    if (tag == from) h->source.set(to, value);
}

NsiHeader readHeader(const std::string& path) {
  std::istringstream lines(ini::readHeaderText(path, "North Star Imaging"));
  NsiHeader h;
  std::string line;
  bool inLocation = false, inFiles = false;
  while (std::getline(lines, line)) {
    const auto [tag, value] = tagged(line);
    if (tag == "location") inLocation = true;
    else if (tag == "/location") inLocation = false;
    else if (tag == "files") inFiles = true;
    else if (tag == "/files") inFiles = false;
    else if (tag == "voxels") h.voxels = header::parseInts(path, "<Voxels>", value, 3);
    else if (tag == "min" && inLocation) h.min = three(path, "Min", value);
    else if (tag == "max" && inLocation) h.max = three(path, "Max", value);
    else if (tag == "name" && inFiles) h.files.push_back(value);
    else if (tag == "nbslices" && inFiles) {
      if (h.slices.size() + 1 != h.files.size()) throw InputError(path, "<NbSlices> without a <Name> before it");
      h.slices.push_back(header::parseInt(path, "<NbSlices>", value));
    } else if (tag == "bit depth") h.bitDepth = static_cast<int>(header::parseInt(path, "<Bit Depth>", value));
    else record(&h, tag, value);
  }
  if (h.voxels.empty()) throw InputError(path, "no <Voxels> line: not a North Star Imaging header");
  if (h.min.empty() || h.max.empty()) throw InputError(path, "no <Location> with <Min> and <Max>: the voxel size is unknown");
  if (h.files.empty()) throw InputError(path, "no <Files> with <Name> lines: no data file");
  if (h.slices.size() != h.files.size()) throw InputError(path, "a <Name> in <Files> without its <NbSlices>");
  return h;
}

VoxelType typeOf(const std::string& path, int bits) {
  if (bits == 8) return VoxelType::UInt8;
  if (bits == 16) return VoxelType::UInt16;
  if (bits == 32) return VoxelType::Float32;
  throw InputError(path, "<Bit Depth> " + std::to_string(bits) + " is not supported (8, 16 or 32)");
}

}  // namespace

SliceSourcePtr openNsi(const std::string& path, std::optional<Endian> endian) {
  NsiHeader h = readHeader(path);
  ScanInfo info;
  static constexpr std::array<int, 3> kFileAxis{2, 0, 1};  // file axis a is NSI's number kFileAxis[a]
  for (int a = 0; a < 3; ++a) {
    const int n = kFileAxis[static_cast<std::size_t>(a)];
    info.dims[a] = h.voxels[n];
    if (info.dims[a] <= 0) throw InputError(path, "<Voxels>: each size must be at least 1");
    info.spacing[a] = (h.max[n] - h.min[n]) / static_cast<double>(info.dims[a]);
    info.origin[a] = h.min[n] + info.spacing[a] / 2;
  }
  info.type = typeOf(path, h.bitDepth);
  h.source.set("voxel_size", std::to_string(info.spacing[0]) + " " + std::to_string(info.spacing[1]) + " " +
                                 std::to_string(info.spacing[2]));
  info.source = h.source;
  validateScanInfo(path, info);
  std::vector<std::string> files;
  for (const auto& name : h.files) files.push_back(header::resolvePath(path, name));
  const Endian e = endian.value_or(Endian::Little);
  auto open = [path, e](const std::string& file, const ScanInfo& slab) {
    return openRawData(file, slab, 0, e, /*exactSize=*/true, path);
  };
  return openSlabFiles(path, info, files, h.slices, open);
}

}  // namespace ctvdb::io
