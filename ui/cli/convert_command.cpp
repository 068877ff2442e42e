// ctvdb convert SCAN OUT [--float]: OUT's extension picks the format (io/export_format.h): .vdb,
// .mha, .mhd (+ .raw), .nrrd, .tif/.tiff or a folder path ending in '/' (TIFF slices); any other
// extension is an error before the scan is read. --crop and --downsample apply as for any command.
//
// A ctvdb .vdb (not --float) keeps the scan's content hash, so its analysis cache has the same key
// but another place (OUT.vdb.ctvdb-cache...): convert stores the analysis and every level of detail
// there too, so a later render or analysis of OUT.vdb finds them. The source's cached analysis and
// levels are reused where they are (otherwise computed from the scan in memory and cached for the
// source as well). --no-cache stores nothing; --no-lod no levels.
#include <cstdio>
#include <memory>

#include "io/export_format.h"
#include "io/input_error.h"
#include "sparse/lod_cache.h"
#include "sparse/lod_level.h"
#include "sparse/scan_cache.h"
#include "sparse/vdb_file.h"
#include "sparse/volume_slices.h"
#include "ui/cli/commands.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

// The analysis and the levels of `source`, stored for `copy` (the same voxels elsewhere).
void cacheForCopy(const sparse::Volume& source, const sparse::Volume& copy, const sparse::ScanCache& cache,
                  io::Interrupter* progress) {
  // The source's own analysis (no levels: those are made below, once, for the copy).
  const sparse::ScanAnalysis a = sparse::analyzeScan(source, sparse::ScanCache(cache.enabled(), false), progress);
  cache.store(copy, a);
  if (!cache.levels()) return;
  const int last = sparse::coarserLevelCount(source.scan().dims);
  int built = 0, reused = 0, stored = 0;
  sparse::Volume previous;
  for (int l = 1; l <= last; ++l) {
    std::optional<sparse::Volume> lod = sparse::loadLodLevel(cache, copy, l);
    if (lod) {
      previous = std::move(*lod);
      continue;
    }
    lod = sparse::loadLodLevel(cache, source, l);
    if (lod) ++reused;
    else {
      lod = sparse::buildLodLevel(l == 1 ? source : previous, progress);
      ++built;
    }
    stored += !sparse::storeLodLevel(cache, copy, l, *lod).empty();
    previous = std::move(*lod);
  }
  if (stored > 0)
    std::fprintf(stderr, "stored the analysis and %d levels of detail in the cache of %s (%d built, %d from the source's cache)\n",
                 stored, copy.info().sourcePath.c_str(), built, reused);
}

}  // namespace

void addConvertCommand(CLI::App& app) {
  auto args = std::make_shared<sparse::ScanRequest>();
  auto out = std::make_shared<std::string>();
  auto asFloat = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("convert", "Write a scan as .vdb, MetaImage, NRRD or TIFF (by OUT's extension)");
  addScanOptions(*cmd, *args);
  addLodOption(*cmd, *args);
  cmd->add_option("out", *out,
                  "The file to write: .vdb, .mha, .mhd (+ .raw), .nrrd, .tif/.tiff (multi-page) or DIR/ (TIFF slices)")
      ->required();
  cmd->add_flag("--float", *asFloat, "A standard FloatGrid named \"density\" that any OpenVDB reader opens (.vdb only)");
  cmd->callback([args, out, asFloat] {
    const io::ExportFormat format = io::exportFormatFor(*out);
    if (*asFloat && format != io::ExportFormat::Vdb) throw io::InputError(*out, "--float applies to .vdb output only");
    const sparse::Volume v = sparse::loadVolume(*args);
    io::ProgressBar progress(io::progressEnabled());
    if (format != io::ExportFormat::Vdb) {
      const io::SliceSourcePtr slices = sparse::volumeSlices(v);
      io::writeExport(format, *out, *slices, &progress);
      std::fprintf(stderr, "wrote %s (%s, %s)\n", out->c_str(), io::toString(format), io::toString(v.scan().type));
      return;
    }
    sparse::writeVolumeVdb(v, *out, *asFloat, &progress);
    std::fprintf(stderr, "wrote %s (%s grid \"density\")\n", out->c_str(),
                 *asFloat ? "FloatGrid" : sparse::toString(v.info().storage));
    const sparse::ScanCache cache = sparse::scanCache(*args);
    if (!*asFloat && cache.enabled()) {
      // Opened as any later command opens it (delayed loading: no voxels are read here).
      const sparse::Volume copy = sparse::readVolumeVdb(*out);
      if (copy.info().contentHash == v.info().contentHash && copy.scan().dims == v.scan().dims)
        cacheForCopy(v, copy, cache, &progress);
    }
  });
}

}  // namespace ctvdb::cli
