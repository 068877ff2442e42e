#include "sparse/load_scan.h"

#include <cstdio>

#include <sys/stat.h>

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

namespace {

std::string planNote(const char* from, const ChunkPlan& plan, std::int64_t budgetBytes) {
  char note[320];
  std::snprintf(note, sizeof(note),
                "out of core (%s): %zu chunks of %lld block layers (%lld slices), about %.0f MB a window, budget %.0f MB%s",
                from, plan.chunks.size(), static_cast<long long>(plan.blockLayers),
                static_cast<long long>(plan.blockLayers * 8), plan.windowBytes / 1048576.0, budgetBytes / 1048576.0,
                plan.fits ? "" : " (too small: one layer per chunk)");
  return note;
}

}  // namespace

OpenedScan openScanWithin(const std::string& path, const LoadOptions& options, std::int64_t budgetBytes,
                          io::Interrupter* progress) {
  OpenedScan out;
  const io::ScanFormat format = io::detectScanFormat(path);
  std::unique_ptr<ScanChunks> chunks;
  const char* from = "";
  if (format == io::ScanFormat::Vdb) {
    if (!options.ingest.airBelow && !options.ingest.quantize) {
      try {
        chunks = vdbFileChunks(path);
        from = "delay-loaded .vdb";
      } catch (const io::InputError&) {
        chunks.reset();  // a foreign FloatGrid, or not readable: loadScan below says why
      }
    }
  } else if (!(options.ingest.quantize)) {
    chunks = sourceChunks(path, options);  // reads the header only
    from = "streamed from the reader";
  }
  if (chunks) {
    // A delay-loaded .vdb maps its file: a window's compressed leaves, and the topology section
    // each clipped read walks, count in resident memory while the window lives. So the budget
    // left for windows shrinks by the share of the file's bytes per block.
    std::int64_t budget = budgetBytes;
    if (format == io::ScanFormat::Vdb) {
      const VolumeInfo& info = chunks->header().info();
      const auto& d = info.scan.dims;
      const std::int64_t blocks = ((d[0] + 7) / 8) * ((d[1] + 7) / 8) * ((d[2] + 7) / 8);
      struct stat st {};
      const std::int64_t file = ::stat(path.c_str(), &st) == 0 ? static_cast<std::int64_t>(st.st_size) : 0;
      const std::int64_t mapped = blocks > 0 ? file / blocks : 0, window = windowBytesPerBlock(info);
      const std::int64_t fixed = blocks * (scanBytesPerBlock() + 64);
      if (budget > fixed) budget = fixed + (budget - fixed) * window / (window + mapped);
      budget -= blocks * 64;
    }
    ChunkPlan plan = planChunks(chunks->header().info(), budget, 1);
    if (!plan.whole()) {
      out.note = planNote(from, plan, budgetBytes);
      out.chunks = std::move(chunks);
      out.plan = std::move(plan);
      return out;
    }
    chunks.reset();
  }
  Volume volume = loadScan(path, options, progress);
  out.plan = wholeScanPlan(volume.info());
  out.chunks = memoryChunks(volume);
  return out;
}

}  // namespace ctvdb::sparse
