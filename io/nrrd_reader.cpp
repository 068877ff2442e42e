// NRRD (.nrrd attached / .nhdr detached) reader: "field: value" lines after the NRRD000X magic,
// '#' comments, "key:=value" pairs ignored. Attached data starts after the first empty line.
// Non-axis-aligned space directions are accepted: their vector norms become the spacing and the
// rotation is dropped (ctvdb grids are axis-aligned).
#include "io/nrrd_reader.h"

#include <optional>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "io/header_text.h"
#include "io/input_error.h"
#include "io/raw_reader.h"
#include "io/zlib_stream.h"

namespace ctvdb::io {
namespace {

using header::parseInt;
using header::splitWords;
using header::toLower;
using header::trim;

struct NrrdHeader {
  std::map<std::string, std::string> fields;  // lower-case field name -> value
  std::vector<std::string> listFiles;         // the lines after "data file: LIST"
  std::int64_t dataOffset = 0;                // byte after the empty line (attached data)

  const std::string* find(const std::string& key) const {
    auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  }
};

bool isListValue(const std::string& value) {
  const auto words = splitWords(value);
  return !words.empty() && toLower(words[0]) == "list";
}

void readListFiles(header::LineReader& reader, std::vector<std::string>* files) {
  std::string line;
  while (reader.next(&line) && !trim(line).empty()) files->push_back(trim(line));
}

NrrdHeader readHeader(const std::string& path) {
  NrrdHeader h;
  header::LineReader reader(path);
  std::string line;
  bool gotLine = false;
  try {
    gotLine = reader.next(&line);
  } catch (const InputError&) {  // binary junk in the first line
  }
  if (!gotLine || line.rfind("NRRD000", 0) != 0) throw InputError(path, "not a NRRD file (wrong magic)");
  while (reader.next(&line)) {
    if (line.empty()) break;  // end of the header; attached data follows
    if (line[0] == '#') continue;
    const auto colon = line.find(": ");
    if (line.find(":=") != std::string::npos && (colon == std::string::npos || line.find(":=") < colon)) continue;
    if (colon == std::string::npos)
      throw InputError(path, "line " + std::to_string(reader.lineNumber()) + ": expected 'field: value'");
    std::string key = toLower(trim(line.substr(0, colon)));
    if (key == "datafile") key = "data file";
    h.fields[key] = trim(line.substr(colon + 2));
    if (key == "data file" && isListValue(h.fields[key])) {
      readListFiles(reader, &h.listFiles);
      break;
    }
  }
  h.dataOffset = reader.offset();
  return h;
}

const std::string& required(const std::string& path, const NrrdHeader& h, const std::string& key) {
  const std::string* v = h.find(key);
  if (!v) throw InputError(path, "missing field '" + key + "'");
  return *v;
}

VoxelType nrrdType(const std::string& path, const std::string& value) {
  const std::string t = toLower(value);
  for (const char* n : {"uchar", "unsigned char", "uint8", "uint8_t"})
    if (t == n) return VoxelType::UInt8;
  for (const char* n : {"short", "short int", "signed short", "signed short int", "int16", "int16_t"})
    if (t == n) return VoxelType::Int16;
  for (const char* n : {"ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t"})
    if (t == n) return VoxelType::UInt16;
  if (t == "float") return VoxelType::Float32;
  throw InputError(path, "unsupported type '" + value + "' (supported: uchar, short, ushort, float)");
}

// Parses "(1,0,0) none (0,2,0)" into vectors; "none" becomes an empty vector.
std::vector<std::vector<double>> parseVectors(const std::string& path, const std::string& key, const std::string& value) {
  std::vector<std::vector<double>> out;
  std::size_t i = 0;
  while (i < value.size()) {
    if (value[i] == ' ' || value[i] == '\t') {
      ++i;
    } else if (value[i] == '(') {
      const auto close = value.find(')', i);
      if (close == std::string::npos) throw InputError(path, key + ": missing ')'");
      std::vector<double> v;
      std::string inner = value.substr(i + 1, close - i - 1);
      std::size_t start = 0;
      while (start <= inner.size()) {
        const auto comma = std::min(inner.find(',', start), inner.size());
        v.push_back(header::parseDouble(path, key, trim(inner.substr(start, comma - start))));
        start = comma + 1;
      }
      out.push_back(v);
      i = close + 1;
    } else if (value.compare(i, 4, "none") == 0) {
      out.emplace_back();
      i += 4;
    } else {
      throw InputError(path, key + ": expected '(x,y,z)' or 'none'");
    }
  }
  return out;
}

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Reads sizes, spacings / space directions and the origin. `first` is the first spatial axis (1
// for 4-D files whose first size is 1).
ScanInfo scanInfo(const std::string& path, const NrrdHeader& h) {
  const std::int64_t dim = parseInt(path, "dimension", required(path, h, "dimension"));
  if (dim != 3 && dim != 4) throw InputError(path, "dimension must be 3, got " + std::to_string(dim));
  const auto sizes = header::parseInts(path, "sizes", required(path, h, "sizes"), static_cast<std::size_t>(dim));
  const std::size_t first = static_cast<std::size_t>(dim - 3);
  if (dim == 4 && sizes[0] != 1)
    throw InputError(path, "dimension 4 is supported only with one sample per voxel (first size 1), got " +
                               std::to_string(sizes[0]));
  ScanInfo info;
  info.dims = {sizes[first], sizes[first + 1], sizes[first + 2]};
  info.type = nrrdType(path, required(path, h, "type"));
  if (const auto* d = h.find("space directions")) {
    const auto vectors = parseVectors(path, "space directions", *d);
    if (vectors.size() != static_cast<std::size_t>(dim))
      throw InputError(path, "space directions: expected " + std::to_string(dim) + " entries");
    for (int a = 0; a < 3; ++a) {
      if (vectors[first + a].empty()) throw InputError(path, "space directions: a spatial axis is 'none'");
      info.spacing[a] = norm(vectors[first + a]);
    }
  } else if (const auto* s = h.find("spacings")) {
    const auto words = splitWords(*s);
    if (words.size() != static_cast<std::size_t>(dim))
      throw InputError(path, "spacings: expected " + std::to_string(dim) + " numbers");
    for (int a = 0; a < 3; ++a) info.spacing[a] = header::parseDouble(path, "spacings", words[first + a]);
  }
  if (const auto* o = h.find("space origin")) {
    const auto v = parseVectors(path, "space origin", *o);
    if (v.size() != 1 || v[0].size() != 3) throw InputError(path, "space origin: expected '(x,y,z)'");
    info.origin = {v[0][0], v[0][1], v[0][2]};
  }
  if (const auto* u = h.find("space units"); u && !splitWords(*u).empty()) {
    std::string unit = splitWords(*u)[0];
    if (unit.size() >= 2 && unit.front() == '"' && unit.back() == '"') info.units = unit.substr(1, unit.size() - 2);
  }
  validateScanInfo(path, info);
  return info;
}

struct Payload {
  bool gzip = false;
  Endian endian = Endian::Little;
  std::int64_t byteSkip = 0;  // -1: the data are the last bytes of the file (raw only)
  std::int64_t lineSkip = 0;
};

Payload payload(const std::string& path, const NrrdHeader& h, const ScanInfo& info, std::optional<Endian> endian) {
  Payload p;
  const std::string encoding = toLower(required(path, h, "encoding"));
  if (encoding == "gzip" || encoding == "gz") p.gzip = true;
  else if (encoding != "raw") throw InputError(path, "unsupported encoding '" + encoding + "' (supported: raw, gzip)");
  if (endian) p.endian = *endian;
  else if (bytesPerVoxel(info.type) > 1) {
    const std::string* e = h.find("endian");
    if (!e) throw InputError(path, std::string("missing field 'endian' (needed for type ") + toString(info.type) + ")");
    if (toLower(*e) == "big") p.endian = Endian::Big;
    else if (toLower(*e) != "little") throw InputError(path, "endian: expected little or big, got '" + *e + "'");
  }
  if (const auto* b = h.find("byte skip")) p.byteSkip = parseInt(path, "byte skip", *b);
  if (p.byteSkip < -1) throw InputError(path, "byte skip must be -1 or more");
  if (p.byteSkip == -1 && p.gzip) throw InputError(path, "byte skip -1 works only with raw encoding");
  if (const auto* l = h.find("line skip")) p.lineSkip = parseInt(path, "line skip", *l);
  if (p.lineSkip < 0) throw InputError(path, "line skip must not be negative");
  return p;
}

// The offset just after `lines` newlines counted from `base`.
std::int64_t skipLines(const std::string& file, std::int64_t base, std::int64_t lines) {
  if (lines == 0) return base;
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) throw InputError(file, std::string("cannot open: ") + std::strerror(errno));
  std::int64_t offset = base;
  if (fseeko(f, static_cast<off_t>(base), SEEK_SET) == 0) {
    for (int c; lines > 0 && (c = std::getc(f)) != EOF; ++offset)
      if (c == '\n') --lines;
  }
  std::fclose(f);
  if (lines > 0) throw InputError(file, "truncated data: the file ends inside the lines that 'line skip' skips");
  return offset;
}

// For gzip, byte skip counts decompressed bytes (as in teem); line skip always counts file lines.
SliceSourcePtr openPayload(const std::string& headerPath, const std::string& file, const ScanInfo& info,
                           const Payload& p, std::int64_t base) {
  const std::int64_t size = header::fileSize(file);
  const std::int64_t start = skipLines(file, base, p.lineSkip);
  if (p.gzip) return openCompressedData(file, info, start, -1, p.endian, p.byteSkip, headerPath);
  std::int64_t offset = 0;
  if (p.byteSkip != -1 && __builtin_add_overflow(start, p.byteSkip, &offset))
    throw InputError(headerPath, "byte skip " + std::to_string(p.byteSkip) + " is beyond any file");
  if (p.byteSkip == -1) {
    offset = size - info.totalBytes();
    if (offset < start)
      throw InputError(file, "truncated data: " + dimsString(info.dims) + " " + toString(info.type) + " needs " +
                                 std::to_string(info.totalBytes()) + " bytes, the file has " + std::to_string(size - start));
  }
  return openRawData(file, info, offset, p.endian, /*exactSize=*/true, headerPath);
}

// `subdim` is the dimension of each file (default: one less than the scan), counting the leading
// size-1 axis of 4-D files; files of one spatial dimension less are slices, otherwise slabs.
SliceSourcePtr openFileList(const std::string& path, const ScanInfo& info, const Payload& p,
                            const std::vector<std::string>& files, std::int64_t dim, const std::string& subdim) {
  const std::int64_t spatial = subdim.empty() ? 2 : parseInt(path, "data file", subdim) - (dim - 3);
  if (spatial != 2 && spatial != 3)
    throw InputError(path, "data file: sub-dimension " + subdim + " is not supported (slices or 3-D slabs only)");
  if (spatial == 2 && static_cast<std::int64_t>(files.size()) != info.dims[2])
    throw InputError(path, "header and data sizes disagree: " + std::to_string(files.size()) + " slice files for " +
                               std::to_string(info.dims[2]) + " slices");
  auto open = [path, p](const std::string& file, const ScanInfo& slab) { return openPayload(path, file, slab, p, 0); };
  return openSlabFiles(path, info, files, open);
}

SliceSourcePtr openData(const std::string& path, const NrrdHeader& h, const ScanInfo& info, std::optional<Endian> endian) {
  const Payload p = payload(path, h, info, endian);
  const std::int64_t dim = parseInt(path, "dimension", *h.find("dimension"));
  const std::string* dataFile = h.find("data file");
  if (!dataFile) return openPayload(path, path, info, p, h.dataOffset);
  const auto words = splitWords(*dataFile);
  if (words.empty()) throw InputError(path, "data file is empty");
  if (toLower(words[0]) == "list") {
    std::vector<std::string> files;
    for (const auto& name : h.listFiles) files.push_back(header::resolvePath(path, name));
    return openFileList(path, info, p, files, dim, words.size() > 1 ? words[1] : "");
  }
  if (words[0].find('%') != std::string::npos && words.size() >= 4) {
    const auto files = header::expandFilePattern(path, words[0], parseInt(path, "data file", words[1]),
                                                 parseInt(path, "data file", words[2]),
                                                 parseInt(path, "data file", words[3]));
    return openFileList(path, info, p, files, dim, words.size() > 4 ? words[4] : "");
  }
  return openPayload(path, header::resolvePath(path, *dataFile), info, p, 0);
}

}  // namespace

SliceSourcePtr openNrrd(const std::string& path, std::optional<Endian> endian) {
  const NrrdHeader h = readHeader(path);
  const ScanInfo info = scanInfo(path, h);
  return openData(path, h, info, endian);
}

}  // namespace ctvdb::io
