#include "io/open_scan.h"

#include <algorithm>
#include <cctype>
#include <sys/stat.h>

#include "io/input_error.h"
#include "io/metaimage_reader.h"
#include "io/nrrd_reader.h"
#include "io/tiff_reader.h"
#include "io/vgi_reader.h"

namespace ctvdb::io {
namespace {
std::string lowerExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

ScanFormat detectScanFormat(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return ScanFormat::TiffStack;
  const std::string ext = lowerExtension(path);
  if (ext == "raw" || ext == "vol" || ext == "bin" || ext == "dat") return ScanFormat::Raw;
  if (ext == "mhd" || ext == "mha") return ScanFormat::MetaImage;
  if (ext == "nrrd" || ext == "nhdr") return ScanFormat::Nrrd;
  if (ext == "tif" || ext == "tiff") return ScanFormat::TiffStack;
  if (ext == "vgi") return ScanFormat::Vgi;
  if (ext == "vdb") return ScanFormat::Vdb;
  return ScanFormat::Unknown;
}

const char* toString(ScanFormat format) {
  switch (format) {
    case ScanFormat::Raw: return "raw";
    case ScanFormat::MetaImage: return "MetaImage";
    case ScanFormat::Nrrd: return "NRRD";
    case ScanFormat::TiffStack: return "TIFF stack";
    case ScanFormat::Vgi: return "VGStudio VGI";
    case ScanFormat::Vdb: return "OpenVDB";
    case ScanFormat::Unknown: return "unknown";
  }
  return "unknown";
}

SliceSourcePtr openScan(const std::string& path, const RawOptions& raw) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "no such file or folder");
  switch (detectScanFormat(path)) {
    case ScanFormat::Raw: return openRaw(path, raw);
    case ScanFormat::MetaImage: return openMetaImage(path);
    case ScanFormat::Nrrd: return openNrrd(path);
    case ScanFormat::TiffStack: return openTiffStack(path);
    case ScanFormat::Vgi: return openVgi(path);
    case ScanFormat::Vdb: throw InputError(path, "a .vdb file is read into a tree directly, not as slices");
    case ScanFormat::Unknown: break;
  }
  if (raw.dims && raw.type) return openRaw(path, raw);
  throw InputError(path, "unknown scan format (expected .raw, .mhd/.mha, .nrrd/.nhdr, .tif/.tiff or a folder of "
                         "TIFF slices, .vgi or .vdb; give --dims and --type to read it as raw)");
}

}  // namespace ctvdb::io
