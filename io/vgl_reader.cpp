#include "io/vgl_reader.h"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "io/header_text.h"
#include "io/input_error.h"
#include "io/raw_reader.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kMaxXmlBytes = 256u << 20;

std::string inflateFile(const std::string& path) {
  header::fileSize(path);
  gzFile in = gzopen(path.c_str(), "rb");
  if (!in) throw InputError(path, "cannot open");
  std::string xml;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(in, buf, sizeof buf)) > 0) {
    xml.append(buf, static_cast<std::size_t>(n));
    if (xml.size() > kMaxXmlBytes) break;
  }
  int err = 0;
  const char* why = gzerror(in, &err);
  const std::string message = err != Z_OK && err != Z_STREAM_END ? why : "";
  gzclose(in);
  if (!message.empty()) throw InputError(path, "corrupt compressed data: " + message);
  if (xml.size() > kMaxXmlBytes) throw InputError(path, "not a VGL project: more than 256 MB of XML");
  return xml;
}

struct XmlDoc {
  void operator()(xmlDoc* d) const { xmlFreeDoc(d); }
};

std::string attribute(xmlNode* n, const char* name) {
  xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
  std::string s = v ? reinterpret_cast<const char*>(v) : "";
  xmlFree(v);
  return s;
}

std::string text(xmlNode* n) {
  xmlChar* v = xmlNodeGetContent(n);
  std::string s = v ? header::trim(reinterpret_cast<const char*>(v)) : "";
  xmlFree(v);
  return s;
}

using Properties = std::map<std::string, std::string>;  // the first of each name

void collect(xmlNode* n, std::vector<Properties>* volumes) {
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (xmlStrcmp(n->name, BAD_CAST "object") == 0 && attribute(n, "class") == "VGLSampleGridImportRaw") {
      Properties p;
      for (xmlNode* c = n->children; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE && xmlStrcmp(c->name, BAD_CAST "property") == 0)
          p.emplace(attribute(c, "name"), text(c));
      volumes->push_back(std::move(p));
      continue;
    }
    collect(n->children, volumes);
  }
}

std::vector<Properties> readVolumes(const std::string& path) {
  const std::string xml = inflateFile(path);
  std::unique_ptr<xmlDoc, XmlDoc> doc(xmlReadMemory(xml.data(), static_cast<int>(xml.size()), path.c_str(), nullptr,
                                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
  if (!doc) throw InputError(path, "not a VGL project: the XML does not parse");
  std::vector<Properties> volumes;
  collect(xmlDocGetRootElement(doc.get()), &volumes);
  if (volumes.empty()) throw InputError(path, "the project holds no raw volume (no VGLSampleGridImportRaw object)");
  return volumes;
}

const std::string& property(const std::string& path, const Properties& p, const char* name) {
  const auto it = p.find(name);
  if (it == p.end() || it->second.empty()) throw InputError(path, std::string("the volume has no ") + name);
  return it->second;
}

VoxelType sampleType(const std::string& path, const std::string& t) {
  if (t == "UInt8") return VoxelType::UInt8;
  if (t == "Int16") return VoxelType::Int16;
  if (t == "UInt16") return VoxelType::UInt16;
  if (t == "Float") return VoxelType::Float32;
  throw InputError(path, "SampleDataType " + t + " is not supported (UInt8, Int16, UInt16, Float)");
}

// As written, else (a path from another machine) its base name beside the project.
std::string dataFile(const std::string& path, std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  std::error_code ec;
  const fs::path written(name);
  const bool windows = name.size() > 2 && name[1] == ':';
  const fs::path here = fs::path(path).parent_path() / written.filename();
  if (!windows && fs::is_regular_file(written.is_absolute() ? written : fs::path(path).parent_path() / written, ec))
    return (written.is_absolute() ? written : fs::path(path).parent_path() / written).string();
  if (fs::is_regular_file(here, ec)) return here.string();
  throw InputError(path, "data file \"" + name + "\" not found (looked for " + here.string() + " too)");
}

}  // namespace

SliceSourcePtr openVgl(const std::string& path, std::optional<Endian> endian) {
  const std::vector<Properties> volumes = readVolumes(path);
  const Properties& v = volumes.front();
  ScanInfo info;
  const auto size = header::parseInts(path, "GridSize", property(path, v, "GridSize"), 3);
  info.dims = {size[0], size[1], size[2]};
  if (v.count("SamplingDistance")) {
    const auto d = header::parseDoubles(path, "SamplingDistance", property(path, v, "SamplingDistance"), 3);
    info.spacing = {d[0], d[1], d[2]};
  }
  if (v.count("Origin")) {
    const auto o = header::parseDoubles(path, "Origin", property(path, v, "Origin"), 3);
    info.origin = {o[0], o[1], o[2]};
  }
  info.type = sampleType(path, property(path, v, "SampleDataType"));
  validateScanInfo(path, info);
  const std::string data = dataFile(path, property(path, v, "FileName"));
  info.source.set("volumes_in_project", std::to_string(volumes.size()));
  for (std::size_t i = 1; i < volumes.size(); ++i)
    if (volumes[i].count("FileName")) info.source.set("other_volume_" + std::to_string(i), volumes[i].at("FileName"));
  return openRawData(data, info, 0, endian.value_or(Endian::Little), /*exactSize=*/true, path);
}

}  // namespace ctvdb::io
