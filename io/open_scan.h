// Opens any scan file ctvdb reads (except .vdb, which sparse/load_scan.h reads into a tree
// directly) as a SliceSource, choosing the reader by extension.
#pragma once
#include <string>

#include "io/raw_reader.h"
#include "io/slice_source.h"

namespace ctvdb::io {

enum class ScanFormat { Raw, MetaImage, Nrrd, TiffStack, Vgi, Vdb, Unknown };

ScanFormat detectScanFormat(const std::string& path);
const char* toString(ScanFormat format);

// `raw` is used for raw files only. Throws InputError for a missing file or an unknown format.
SliceSourcePtr openScan(const std::string& path, const RawOptions& raw = {});

}  // namespace ctvdb::io
