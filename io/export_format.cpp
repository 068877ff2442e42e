#include "io/export_format.h"

#include <filesystem>

#include "io/header_text.h"
#include "io/input_error.h"
#include "io/metaimage_writer.h"
#include "io/single_file_writers.h"
#include "io/tiff_writer.h"

namespace ctvdb::io {

ExportFormat exportFormatFor(const std::string& path) {
  if (isTiffFolderPath(path)) return ExportFormat::TiffFolder;
  const std::string ext = header::toLower(std::filesystem::path(path).extension().string());
  if (ext == ".vdb") return ExportFormat::Vdb;
  if (ext == ".mhd") return ExportFormat::Mhd;
  if (ext == ".mha") return ExportFormat::Mha;
  if (ext == ".nrrd") return ExportFormat::Nrrd;
  if (ext == ".tif" || ext == ".tiff") return ExportFormat::TiffFile;
  throw InputError(path, "ctvdb does not write " + (ext.empty() ? std::string("files without an extension") : ext + " files") +
                             ": use .vdb, .mha, .mhd (+ .raw), .nrrd, .tif/.tiff (one multi-page file) or a folder "
                             "path ending in / (TIFF slices)");
}

const char* toString(ExportFormat format) {
  switch (format) {
    case ExportFormat::Vdb: return "OpenVDB";
    case ExportFormat::Mhd: return "MetaImage (.mhd + .raw)";
    case ExportFormat::Mha: return "MetaImage";
    case ExportFormat::Nrrd: return "NRRD";
    case ExportFormat::TiffFile: return "multi-page TIFF";
    case ExportFormat::TiffFolder: return "TIFF slices";
  }
  return "";
}

void writeExport(ExportFormat format, const std::string& path, SliceSource& source, Interrupter* progress) {
  switch (format) {
    case ExportFormat::Mhd: return writeMetaImage(path, source, progress);
    case ExportFormat::Mha: return writeMha(path, source, progress);
    case ExportFormat::Nrrd: return writeNrrd(path, source, progress);
    case ExportFormat::TiffFile:
    case ExportFormat::TiffFolder: return writeTiff(path, source, progress);
    case ExportFormat::Vdb: break;
  }
  throw OutputError(path, "internal: .vdb files are written from the tree (sparse/vdb_file.h)");
}

}  // namespace ctvdb::io
