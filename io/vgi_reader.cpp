// VGStudio MAX .vgi headers: INI-like text with {blocks} and [sections], describing a raw .vol.
//
// Keys are case-insensitive and looked up as "section/key"; the first occurrence wins, so in a
// project with several volumes we read the first one. The payload goes through openRawData, which
// checks its size and swaps bytes.
#include "io/vgi_reader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>
#include <vector>

#include "io/ini_keys.h"
#include "io/input_error.h"
#include "io/raw_reader.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

using ini::find;
using Keys = ini::Keys;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Whitespace-separated numbers; false unless every token parses.
template <typename T>
bool parseNumbers(const std::string& text, std::vector<T>* out) {
  std::istringstream in(text);
  std::string token;
  out->clear();
  while (in >> token) {
    char* end = nullptr;
    const T v = std::is_integral<T>::value ? static_cast<T>(std::strtoll(token.c_str(), &end, 10))
                                           : static_cast<T>(std::strtod(token.c_str(), &end));
    if (end == token.c_str() || *end != '\0') return false;
    out->push_back(v);
  }
  return true;
}

std::array<std::int64_t, 3> parseSize(const std::string& vgi, const Keys& keys) {
  const std::string* size = find(keys, {"file1/size", "representation/size"});
  if (!size) throw InputError(vgi, "no size in the VGI header (expected \"size = X Y Z\" in [file1])");
  std::vector<std::int64_t> v;
  if (!parseNumbers(*size, &v) || v.size() != 3)
    throw InputError(vgi, "bad size \"" + *size + "\" in the VGI header: expected three integers");
  return {v[0], v[1], v[2]};
}

VoxelType parseType(const std::string& vgi, const Keys& keys) {
  const std::string* type = find(keys, {"file1/datatype", "representation/datatype"});
  const std::string* bitsText = find(keys, {"file1/bitsperelement", "representation/bitsperelement"});
  if (!type) throw InputError(vgi, "no datatype in the VGI header");
  if (!bitsText) throw InputError(vgi, "no bitsperelement in the VGI header");
  const std::string t = lower(*type);
  const int bits = std::atoi(bitsText->c_str());
  const bool isFloat = t.find("float") != std::string::npos || t.find("real") != std::string::npos;
  const bool isUnsigned = t.find("unsigned") != std::string::npos;
  const bool isSigned = !isUnsigned && t.find("signed") != std::string::npos;
  if (isUnsigned && bits == 8) return VoxelType::UInt8;
  if (isUnsigned && bits == 16) return VoxelType::UInt16;
  if (isSigned && bits == 16) return VoxelType::Int16;
  if (isFloat && bits == 32) return VoxelType::Float32;
  throw InputError(vgi, "unsupported data type \"" + *type + "\" with " + *bitsText +
                            " bits (supported: unsigned integer 8/16, signed integer 16, float 32)");
}

std::int64_t parseSkipHeader(const std::string& vgi, const Keys& keys) {
  const std::string* skip = find(keys, {"file1/skipheader"});
  if (!skip) return 0;
  std::vector<std::int64_t> v;
  if (!parseNumbers(*skip, &v) || v.size() != 1 || v[0] < 0)
    throw InputError(vgi, "bad SkipHeader \"" + *skip + "\": expected a byte count");
  return v[0];
}

Endian parseEndian(const Keys& keys) {
  const std::string* e = find(keys, {"file1/endian", "file1/byteorder", "representation/endian"});
  if (!e) return Endian::Little;
  const std::string v = lower(*e);
  return v.find("big") != std::string::npos || v == "motorola" ? Endian::Big : Endian::Little;
}

// "resolution = 0.05 0.05 0.05", or one value for all three axes.
void parseGeometry(const std::string& vgi, const Keys& keys, ScanInfo* info) {
  if (const std::string* res = find(keys, {"geometry/resolution", "geometry/spacing"})) {
    std::vector<double> v;
    if (!parseNumbers(*res, &v) || (v.size() != 1 && v.size() != 3))
      throw InputError(vgi, "bad resolution \"" + *res + "\": expected one or three numbers");
    info->spacing = v.size() == 1 ? std::array<double, 3>{v[0], v[0], v[0]} : std::array<double, 3>{v[0], v[1], v[2]};
  }
  if (const std::string* unit = find(keys, {"geometry/unit"})) {
    if (!unit->empty()) info->units = *unit;
  }
}

std::string unquote(std::string s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) s = s.substr(1, s.size() - 2);
  std::replace(s.begin(), s.end(), '\\', '/');  // written on Windows
  return s;
}

// The data file: Name as written (relative to the .vgi folder), else its base name next to the
// .vgi (projects moved from another machine keep absolute Windows paths), else <stem>.vol/.raw.
std::string findDataFile(const std::string& vgi, const Keys& keys) {
  const fs::path dir = fs::path(vgi).parent_path();
  const fs::path stem = fs::path(vgi).stem();
  std::vector<fs::path> candidates;
  std::string named;
  if (const std::string* name = find(keys, {"file1/name"})) {
    named = unquote(*name);
    const fs::path p(named);
    const bool windowsAbsolute = named.size() > 2 && named[1] == ':';
    if (!windowsAbsolute) candidates.push_back(p.is_absolute() ? p : dir / p);
    if (!p.filename().empty()) candidates.push_back(dir / p.filename());
  }
  for (const char* ext : {".vol", ".raw"}) candidates.push_back(dir / fs::path(stem.string() + ext));
  std::error_code ec;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.string();
  std::string looked;
  for (const auto& c : candidates) looked += (looked.empty() ? "" : ", ") + c.string();
  throw InputError(vgi, "data file " + (named.empty() ? std::string("(no Name in [file1])") : "\"" + named + "\"") +
                            " not found (looked for " + looked + ")");
}

}  // namespace

SliceSourcePtr openVgi(const std::string& path, std::optional<Endian> endian) {
  const Keys keys = ini::parseKeys(ini::readHeaderText(path, "VGI"));
  if (keys.empty()) throw InputError(path, "not a VGI header: no \"key = value\" lines");
  ScanInfo info;
  info.dims = parseSize(path, keys);
  info.type = parseType(path, keys);
  parseGeometry(path, keys, &info);
  validateScanInfo(path, info);
  if (const std::string* format = find(keys, {"file1/fileformat"})) {
    if (lower(unquote(*format)) != "raw")
      throw InputError(path, "unsupported FileFormat \"" + *format + "\" (only raw is supported)");
  }
  const std::int64_t skip = parseSkipHeader(path, keys);
  const std::string data = findDataFile(path, keys);
  // A file with a vendor header may carry a trailer too, so only headerless data must match exactly.
  return openRawData(data, info, skip, endian ? *endian : parseEndian(keys), /*exactSize=*/skip == 0, path);
}

}  // namespace ctvdb::io
