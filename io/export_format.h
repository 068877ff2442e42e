// What `ctvdb convert SCAN OUT` writes, chosen by OUT's extension:
//   .vdb          the tree (sparse/vdb_file.h)
//   .mhd          MetaImage header + .raw beside it (io/metaimage_writer.h)
//   .mha          MetaImage, one file (io/single_file_writers.h)
//   .nrrd         NRRD, one file
//   .tif / .tiff  one multi-page TIFF; a path ending in '/' (or an existing folder): TIFF slices
// Anything else is refused before the scan is read.
#pragma once
#include <string>

#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

enum class ExportFormat { Vdb, Mhd, Mha, Nrrd, TiffFile, TiffFolder };

// Throws InputError(path, "ctvdb does not write ...: use .vdb, .mha, ...") for other extensions.
ExportFormat exportFormatFor(const std::string& path);
const char* toString(ExportFormat format);

// Every format but .vdb, streamed from `source`. Throws OutputError.
void writeExport(ExportFormat format, const std::string& path, SliceSource& source, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
