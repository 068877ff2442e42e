#include "io/open_scan.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>

#include "io/dicom_reader.h"
#include "io/dicom_series.h"
#include "io/info_override.h"
#include "io/input_error.h"
#include "io/metaimage_reader.h"
#include "io/nikon_reader.h"
#include "io/nrrd_reader.h"
#include "io/nsi_reader.h"
#include "io/scv_reader.h"
#include "io/skyscan_reader.h"
#include "io/tiff_reader.h"
#include "io/vgi_reader.h"
#include "io/vgl_reader.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string lowerExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return lower(path.substr(dot + 1));
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// What a folder holds: DICOM files (a DICOMDIR, or files with the "DICM" preamble), a SkyScan
// reconstruction (a *_rec.log), else TIFF slices. Only the first 64 names are looked at.
ScanFormat folderFormat(const std::string& folder) {
  std::error_code ec;
  int looked = 0;
  bool dicom = false;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end && looked < 64; it.increment(ec)) {
    const std::string name = lower(it->path().filename().string());
    if (name.empty() || name[0] == '.' || !it->is_regular_file(ec)) continue;
    ++looked;
    if (endsWith(name, "_rec.log")) return ScanFormat::SkyScan;
    if (name == "dicomdir" || hasDicomPreamble(it->path().string())) dicom = true;
  }
  return dicom ? ScanFormat::Dicom : ScanFormat::TiffStack;
}

void ignoredEndian(const std::string& path, const SourceOptions& o, ScanFormat format) {
  if (o.endian)
    std::fprintf(stderr, "warning: %s: --endian does not apply to %s files (the file records its byte order)\n",
                 path.c_str(), toString(format));
}

SliceSourcePtr openFormat(const std::string& path, ScanFormat format, const RawOptions& raw, const SourceOptions& o) {
  if (format != ScanFormat::Dicom && !o.series.empty())
    throw InputError(path, "--series applies to DICOM files only");
  switch (format) {
    case ScanFormat::Raw: return openRaw(path, raw);
    case ScanFormat::MetaImage: return openMetaImage(path, o.endian);
    case ScanFormat::Nrrd: return openNrrd(path, o.endian);
    case ScanFormat::TiffStack: ignoredEndian(path, o, format); return openTiffStack(path);
    case ScanFormat::Vgi: return openVgi(path, o.endian);
    case ScanFormat::Dicom: ignoredEndian(path, o, format); return openDicom(path, o.series);
    case ScanFormat::SkyScan: ignoredEndian(path, o, format); return openSkyScan(path);
    case ScanFormat::Nikon: return openNikon(path, o.endian);
    case ScanFormat::Vgl: return openVgl(path, o.endian);
    case ScanFormat::Nsi: return openNsi(path, o.endian);
    case ScanFormat::Scv: return openScv(path, o.endian);
    case ScanFormat::Vdb: throw InputError(path, "a .vdb file is read into a tree directly, not as slices");
    case ScanFormat::Unknown: break;
  }
  if (raw.dims && raw.type) return openRaw(path, raw);
  throw InputError(path, "unknown scan format (expected .raw, .mhd/.mha, .nrrd/.nhdr, .tif/.tiff or a folder of "
                         "TIFF slices, DICOM (.dcm, DICOMDIR or a folder), a SkyScan _rec.log or folder, .xtekct/"
                         ".xtekVolume, .vgi, .vgl, .nsihdr, .uint16_scv, or .vdb; give --dims and --type to read it "
                         "as raw)");
}

}  // namespace

ScanFormat detectScanFormat(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return folderFormat(path);
  const std::string ext = lowerExtension(path);
  const std::string name = lower(fs::path(path).filename().string());
  if (ext == "raw" || ext == "vol" || ext == "bin" || ext == "dat") return ScanFormat::Raw;
  if (ext == "mhd" || ext == "mha") return ScanFormat::MetaImage;
  if (ext == "nrrd" || ext == "nhdr") return ScanFormat::Nrrd;
  if (ext == "tif" || ext == "tiff") return ScanFormat::TiffStack;
  if (ext == "vgi") return ScanFormat::Vgi;
  if (ext == "vdb") return ScanFormat::Vdb;
  if (ext == "dcm" || ext == "dicom" || name == "dicomdir") return ScanFormat::Dicom;
  if (ext == "log") return ScanFormat::SkyScan;
  if (ext == "xtekct" || ext == "xtekvolume") return ScanFormat::Nikon;
  if (ext == "vgl") return ScanFormat::Vgl;
  if (ext == "nsihdr") return ScanFormat::Nsi;
  if (ext == "uint16_scv" || ext == "uint8_scv") return ScanFormat::Scv;
  if (ext.empty() && S_ISREG(st.st_mode) && hasDicomPreamble(path)) return ScanFormat::Dicom;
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
    case ScanFormat::Dicom: return "DICOM";
    case ScanFormat::SkyScan: return "SkyScan NRecon";
    case ScanFormat::Nikon: return "Nikon X-Tek";
    case ScanFormat::Vgl: return "VGStudio VGL";
    case ScanFormat::Nsi: return "North Star Imaging";
    case ScanFormat::Scv: return "Zeiss SCV";
    case ScanFormat::Unknown: return "unknown";
  }
  return "unknown";
}

SliceSourcePtr openScan(const std::string& path, const RawOptions& raw) { return openScan(path, raw, {}); }

SliceSourcePtr openScan(const std::string& path, const RawOptions& raw, const SourceOptions& source) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "no such file or folder");
  SliceSourcePtr s = openFormat(path, detectScanFormat(path), raw, source);
  if (source.spacing || source.origin) {
    ScanInfo info = s->info();
    if (source.spacing) info.spacing = *source.spacing;
    if (source.origin) info.origin = *source.origin;
    s = overrideInfo(std::move(s), info);
  }
  return openSubvolume(std::move(s), source.subvolume);
}

}  // namespace ctvdb::io
