#include "sparse/load_scan.h"

#include "io/input_error.h"
#include "io/open_scan.h"
#include "sparse/vdb_file.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

Volume loadScan(const std::string& path, const LoadOptions& options, io::Interrupter* progress) {
  const io::ScanFormat format = io::detectScanFormat(path);
  if (format == io::ScanFormat::Vdb) {
    if (options.ingest.airBelow || options.ingest.quantize)
      throw io::InputError(path, "--air and --quantize apply when a scan is read, not to a .vdb file");
    return readVolumeVdb(path);
  }
  io::SliceSourcePtr source = io::openScan(path, options.raw);
  Volume volume = ingest(*source, options.ingest, progress);
  volume.impl().info.sourcePath = path;  // the file the user named, not a header's data file
  volume.impl().info.sourceFormat = io::toString(format == io::ScanFormat::Unknown ? io::ScanFormat::Raw : format);
  return volume;
}

}  // namespace ctvdb::sparse
