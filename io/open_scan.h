// Opens any scan file ctvdb reads (except .vdb, which sparse/load_scan.h reads into a tree
// directly) as a SliceSource, choosing the reader by extension (a folder: DICOM files, a SkyScan
// reconstruction or TIFF slices, by what it holds).
#pragma once
#include <array>
#include <optional>
#include <string>

#include "io/raw_reader.h"
#include "io/slice_source.h"
#include "io/subvolume.h"

namespace ctvdb::io {

enum class ScanFormat { Raw, MetaImage, Nrrd, TiffStack, Vgi, Vdb, Dicom, SkyScan, Nikon, Vgl, Nsi, Scv, Unknown };

ScanFormat detectScanFormat(const std::string& path);
const char* toString(ScanFormat format);

// What opening any scan may take besides the raw parameters.
struct SourceOptions {
  // Replace the file's spacing and origin (or fill them in where the format has none: TIFF, raw).
  std::optional<std::array<double, 3>> spacing, origin;
  // Replaces the byte order a header states (MetaImage, NRRD, VGI, ...) or assumes (raw payloads
  // without one). Formats decoded by a library (TIFF, DICOM, slice images) record their own; there
  // it is ignored with a warning.
  std::optional<Endian> endian;
  std::string series;   // DICOM: the SeriesInstanceUID to read where a folder holds several
  Subvolume subvolume;  // crop and downsample on load
};

// `raw` is used for raw files only. Throws InputError for a missing file or an unknown format.
SliceSourcePtr openScan(const std::string& path, const RawOptions& raw = {});
SliceSourcePtr openScan(const std::string& path, const RawOptions& raw, const SourceOptions& source);

}  // namespace ctvdb::io
