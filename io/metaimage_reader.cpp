// MetaImage (.mhd / .mha) reader. The header is "Key = Value" lines ending with ElementDataFile;
// keys are matched case-insensitively (ITK writes them CamelCase, some tools do not).
//
// Orientation: TransformMatrix (or Rotation / Orientation) is applied where it flips axes (a
// diagonal of +-1): the flipped axes are read in reverse, so each voxel keeps its world position
// (as ITK reads it). A matrix that permutes axes or rotates is refused: ctvdb grids are
// axis-aligned, and reading the voxels as stored would mirror or turn the part silently. (VTK
// 9.1's vtkMetaImageReader ignores the matrix: it gives the voxels as stored.) A flipped z is
// refused for compressed data, which cannot be streamed backwards.
#include "io/metaimage_reader.h"

#include <cmath>
#include <map>
#include <optional>

#include "io/flip_source.h"
#include "io/header_text.h"
#include "io/input_error.h"
#include "io/raw_reader.h"
#include "io/zlib_stream.h"

namespace ctvdb::io {
namespace {

using header::parseBool;
using header::parseDoubles;
using header::parseInt;
using header::parseInts;

struct MetaHeader {
  std::map<std::string, std::string> fields;  // lower-case key -> value
  std::map<std::string, std::string> names;   // lower-case key -> key as written, for messages
  std::vector<std::string> listFiles;         // the lines after "ElementDataFile = LIST"
  std::int64_t dataOffset = 0;                // byte after the ElementDataFile line (LOCAL data)

  const std::string* find(const std::string& key) const {
    auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  }
  std::string name(const std::string& key) const {
    auto it = names.find(key);
    return it == names.end() ? key : it->second;
  }
};

bool isListValue(const std::string& value) {
  const auto words = header::splitWords(value);
  return !words.empty() && header::toLower(words[0]) == "list";
}

MetaHeader readHeader(const std::string& path) {
  MetaHeader h;
  header::LineReader reader(path);
  std::string line;
  while (reader.next(&line)) {
    const std::string text = header::trim(line);
    if (text.empty()) continue;
    const auto eq = text.find('=');
    if (eq == std::string::npos)
      throw InputError(path, "line " + std::to_string(reader.lineNumber()) +
                                 ": expected 'Key = Value' (is this a MetaImage header?)");
    const std::string key = header::trim(text.substr(0, eq));
    const std::string lower = header::toLower(key);
    h.fields[lower] = header::trim(text.substr(eq + 1));
    h.names[lower] = key;
    if (lower != "elementdatafile") continue;
    // ElementDataFile is the last key: LOCAL voxels start right after this line.
    h.dataOffset = reader.offset();
    if (isListValue(h.fields[lower]))
      while (reader.next(&line))
        if (!header::trim(line).empty()) h.listFiles.push_back(header::trim(line));
    return h;
  }
  throw InputError(path, "no ElementDataFile line: not a MetaImage header");
}

VoxelType elementType(const std::string& path, const std::string& name) {
  if (name == "MET_UCHAR") return VoxelType::UInt8;
  if (name == "MET_SHORT") return VoxelType::Int16;
  if (name == "MET_USHORT") return VoxelType::UInt16;
  if (name == "MET_FLOAT") return VoxelType::Float32;
  throw InputError(path, "unsupported element type " + name + " (supported: MET_UCHAR, MET_SHORT, MET_USHORT, MET_FLOAT)");
}

const std::string& required(const std::string& path, const MetaHeader& h, const std::string& key, const char* shown) {
  const std::string* v = h.find(key);
  if (!v) throw InputError(path, std::string("missing ") + shown);
  return *v;
}

// Everything about the voxel payload that is not ScanInfo.
struct Payload {
  Endian endian = Endian::Little;
  bool compressed = false;
  std::int64_t compressedSize = -1;  // CompressedDataSize, -1 if absent
  std::int64_t headerSize = 0;       // HeaderSize: bytes to skip in each data file, -1: data at the end
};

std::array<double, 3> vector3(const std::string& path, const MetaHeader& h, const std::string& key, int ndims,
                              double fill) {
  const auto v = parseDoubles(path, h.name(key), *h.find(key), static_cast<std::size_t>(ndims));
  return {v[0], v[1], ndims == 3 ? v[2] : fill};
}

ScanInfo scanInfo(const std::string& path, const MetaHeader& h) {
  if (const auto* t = h.find("objecttype"); t && header::toLower(*t) != "image")
    throw InputError(path, "ObjectType " + *t + " is not supported (only Image)");
  const std::int64_t ndims = parseInt(path, "NDims", required(path, h, "ndims", "NDims"));
  if (ndims != 3 && ndims != 2) throw InputError(path, "NDims must be 3 (or 2), got " + std::to_string(ndims));
  const int n = static_cast<int>(ndims);
  ScanInfo info;
  const auto dims = parseInts(path, "DimSize", required(path, h, "dimsize", "DimSize"), static_cast<std::size_t>(n));
  info.dims = {dims[0], dims[1], n == 3 ? dims[2] : 1};
  info.type = elementType(path, required(path, h, "elementtype", "ElementType"));
  if (const auto* c = h.find("elementnumberofchannels"); c && parseInt(path, h.name("elementnumberofchannels"), *c) != 1)
    throw InputError(path, "ElementNumberOfChannels " + *c + " is not supported (only 1)");
  if (h.find("elementspacing")) info.spacing = vector3(path, h, "elementspacing", n, 1.0);
  else if (h.find("elementsize")) info.spacing = vector3(path, h, "elementsize", n, 1.0);
  for (const char* key : {"offset", "origin", "position"})
    if (h.find(key)) {
      info.origin = vector3(path, h, key, n, 0.0);
      break;
    }
  validateScanInfo(path, info);
  return info;
}

// The axes the direction matrix flips; throws for a permutation or a rotation.
std::array<bool, 3> flippedAxes(const std::string& path, const MetaHeader& h, int n) {
  std::array<bool, 3> flip{false, false, false};
  for (const char* key : {"transformmatrix", "rotation", "orientation"}) {
    const auto* m = h.find(key);
    if (!m) continue;
    const auto v = parseDoubles(path, h.name(key), *m, static_cast<std::size_t>(n * n));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const double e = v[static_cast<std::size_t>(r * n + c)];
        const bool ok = r == c ? std::abs(std::abs(e) - 1.0) < 1e-6 : std::abs(e) < 1e-6;
        if (!ok)
          throw InputError(path, h.name(key) + " " + *m + " permutes or rotates the axes: ctvdb reads axis-aligned "
                                 "grids and applies only axis flips (a diagonal of 1 and -1); resample the scan first");
      }
    for (int a = 0; a < n; ++a) flip[static_cast<std::size_t>(a)] = v[static_cast<std::size_t>(a * n + a)] < 0;
    return flip;
  }
  return flip;
}

Payload payload(const std::string& path, const MetaHeader& h, std::optional<Endian> endian) {
  Payload p;
  if (const auto* b = h.find("binarydata"); b && !parseBool(path, h.name("binarydata"), *b))
    throw InputError(path, "ASCII voxel data (BinaryData False) is not supported");
  for (const char* key : {"binarydatabyteordermsb", "elementbyteordermsb"})
    if (const auto* v = h.find(key); v && parseBool(path, h.name(key), *v)) p.endian = Endian::Big;
  if (endian) p.endian = *endian;
  if (const auto* c = h.find("compresseddata")) p.compressed = parseBool(path, h.name("compresseddata"), *c);
  if (const auto* s = h.find("compresseddatasize")) {
    p.compressedSize = parseInt(path, h.name("compresseddatasize"), *s);
    if (p.compressedSize < 0) throw InputError(path, "CompressedDataSize must not be negative");
  }
  if (const auto* s = h.find("headersize")) {
    p.headerSize = parseInt(path, h.name("headersize"), *s);
    if (p.headerSize < -1) throw InputError(path, "HeaderSize must be -1 or more, got " + *s);
  }
  return p;
}

// Opens the voxels of `info` in `file` from byte `base` (plus HeaderSize, or at the end of the file
// if HeaderSize is -1). `compressedSize` is checked against the bytes the file has.
SliceSourcePtr openPayload(const std::string& headerPath, const std::string& file, const ScanInfo& info,
                           const Payload& p, std::int64_t base, std::int64_t compressedSize) {
  const std::int64_t size = header::fileSize(file);
  std::int64_t offset = 0;
  if (p.headerSize != -1 && __builtin_add_overflow(base, p.headerSize, &offset))
    throw InputError(headerPath, "HeaderSize " + std::to_string(p.headerSize) + " is beyond any file");
  if (p.headerSize == -1) {
    if (p.compressed && compressedSize < 0)
      throw InputError(headerPath, "HeaderSize -1 with compressed data needs CompressedDataSize");
    offset = size - (p.compressed ? compressedSize : info.totalBytes());
    if (offset < base)
      throw InputError(file, "truncated data: " + dimsString(info.dims) + " " + toString(info.type) + " needs " +
                                 std::to_string(size - offset) + " bytes, the file has " + std::to_string(size - base));
  }
  if (!p.compressed) return openRawData(file, info, offset, p.endian, /*exactSize=*/true, headerPath);
  if (compressedSize >= 0 && compressedSize != size - offset)
    throw InputError(file, "header and data sizes disagree: CompressedDataSize is " + std::to_string(compressedSize) +
                               " bytes, the file has " + std::to_string(size - offset) + " after the header");
  return openCompressedData(file, info, offset, compressedSize, p.endian, 0, headerPath);
}

// Each slab file holds whole slices; HeaderSize applies to every file (as in ITK).
SliceSourcePtr openFileList(const std::string& path, const ScanInfo& info, const Payload& p,
                            const std::vector<std::string>& files, std::int64_t fileDims) {
  if (fileDims == 2 && static_cast<std::int64_t>(files.size()) != info.dims[2])
    throw InputError(path, "header and data sizes disagree: " + std::to_string(files.size()) +
                               " slice files for " + std::to_string(info.dims[2]) + " slices");
  auto open = [path, p](const std::string& file, const ScanInfo& slab) {
    return openPayload(path, file, slab, p, 0, -1);
  };
  return openSlabFiles(path, info, files, open);
}

std::int64_t listFileDims(const std::string& path, const std::vector<std::string>& words, std::size_t at) {
  if (words.size() <= at) return 2;  // default: one file per slice (NDims - 1)
  const std::string d = header::toLower(words[at]);
  if (d == "2d" || d == "2") return 2;
  if (d == "3d" || d == "3") return 3;
  throw InputError(path, "ElementDataFile: LIST " + words[at] + ": expected 2D or 3D");
}

SliceSourcePtr openData(const std::string& path, const MetaHeader& h, const ScanInfo& info, const Payload& p) {
  const std::string& value = *h.find("elementdatafile");
  const auto words = header::splitWords(value);
  if (words.empty()) throw InputError(path, "ElementDataFile is empty");
  if (header::toLower(value) == "local") return openPayload(path, path, info, p, h.dataOffset, p.compressedSize);
  if (header::toLower(words[0]) == "list") {
    std::vector<std::string> files;
    for (const auto& name : h.listFiles) files.push_back(header::resolvePath(path, name));
    return openFileList(path, info, p, files, listFileDims(path, words, 1));
  }
  if (words[0].find('%') != std::string::npos && words.size() >= 3) {
    const std::string key = "ElementDataFile";
    const std::int64_t step = words.size() >= 4 ? parseInt(path, key, words[3]) : 1;
    const auto files = header::expandFilePattern(path, words[0], parseInt(path, key, words[1]),
                                                 parseInt(path, key, words[2]), step);
    return openFileList(path, info, p, files, listFileDims(path, words, 4));
  }
  // A single detached file; the whole value is the name, so names with spaces work.
  return openPayload(path, header::resolvePath(path, value), info, p, 0, p.compressedSize);
}

}  // namespace

SliceSourcePtr openMetaImage(const std::string& path, std::optional<Endian> endian) {
  const MetaHeader h = readHeader(path);
  const ScanInfo info = scanInfo(path, h);
  const Payload p = payload(path, h, endian);
  const int n = static_cast<int>(parseInt(path, "NDims", *h.find("ndims")));
  const std::array<bool, 3> flip = flippedAxes(path, h, n);
  if (flip[2] && p.compressed)
    throw InputError(path, "TransformMatrix flips z in compressed data, which cannot be read backwards; decompress it first");
  return flipAxes(openData(path, h, info, p), flip);
}

}  // namespace ctvdb::io
