#include "sparse/load_scan.h"

#include <cstdio>

#include "io/input_error.h"
#include "io/open_scan.h"
#include "sparse/freed_memory.h"
#include "sparse/vdb_file.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

Volume loadScan(const std::string& path, const LoadOptions& options, io::Interrupter* progress) {
  const io::ScanFormat format = io::detectScanFormat(path);
  if (format == io::ScanFormat::Vdb) {
    if (options.ingest.airBelow || options.ingest.quantize)
      throw io::InputError(path, "--air and --quantize apply when a scan is read, not to a .vdb file");
    if (options.source.subvolume.active() || options.source.spacing || options.source.origin)
      throw io::InputError(path, "--crop, --downsample, --spacing and --origin apply when a scan is read, not to a .vdb file");
    return readVolumeVdb(path);
  }
  io::SliceSourcePtr source = io::openScan(path, options.raw, options.source);
  const io::ScanInfo& scan = source->info();
  Volume volume;
  if (SlabStats::streams(scan, options.ingest.airBelow.has_value())) {
    // The leaf statistics as the slabs go by, instead of a second pass over the tree.
    auto stats = SlabStats::create(scan, 0, (scan.dims[2] + 7) / 8);
    volume = ingestSlices(*source, options.ingest, 0, scan.dims[2], stats->hook(), progress);
    volume.impl().streamedStats = std::make_shared<const LayerStats>(stats->finish());
  } else {
    volume = ingest(*source, options.ingest, progress);
  }
  volume.impl().info.sourcePath = path;  // the file the user named, not a header's data file
  volume.impl().info.sourceFormat = io::toString(format == io::ScanFormat::Unknown ? io::ScanFormat::Raw : format);
  return volume;
}

namespace {

constexpr std::int64_t kOutOfCoreDecayMs = 1000;  // bench/RESULTS.md: 1 GB at 256 MB, 615 -> 516 MB, +7 % time

std::string planNote(const char* from, const ChunkPlan& plan, std::int64_t budgetBytes, std::int64_t haloLayers,
                     std::int64_t decayMs, bool watched) {
  char note[400];
  std::snprintf(note, sizeof(note),
                "out of core (%s): %zu chunks of %lld block layers (%lld slices) and %lld of halo, about %.0f MB a "
                "window, budget %.0f MB%s",
                from, plan.chunks.size(), static_cast<long long>(plan.blockLayers),
                static_cast<long long>(plan.blockLayers * 8), static_cast<long long>(haloLayers), plan.windowBytes / 1048576.0,
                budgetBytes / 1048576.0, plan.fits ? "" : " (too small: one layer per chunk)");
  std::string out = note;
  if (decayMs >= 0) out += "; freed memory goes back to the system within " + std::to_string(decayMs) + " ms";
  if (watched) out += ", and at once between windows near the budget";
  return out;
}

}  // namespace

OpenedScan openScanWithin(const std::string& path, const LoadOptions& options, std::int64_t budgetBytes,
                          io::Interrupter* progress, std::int64_t haloLayers) {
  OpenedScan out;
  const io::ScanFormat format = io::detectScanFormat(path);
  std::unique_ptr<ScanChunks> chunks;
  const char* from = "";
  if (format == io::ScanFormat::Vdb) {
    if (!options.ingest.airBelow && !options.ingest.quantize) {
      try {
        chunks = vdbFileChunks(path);
        from = ".vdb, delayed loading";
      } catch (const io::InputError&) {
        chunks.reset();  // a foreign FloatGrid, or not readable: loadScan below says why
      }
    }
  } else {
    chunks = sourceChunks(path, options);  // reads the header only
    from = "streamed from the reader";
  }
  if (chunks) {
    ChunkPlan plan = planChunks(chunks->header().info(), budgetBytes, haloLayers, chunks->openBytes());
    if (!plan.whole()) {
      // Each window is freed before the next: its pages should leave the peak, not stay cached.
      const bool watched = keepResidentWithin(budgetBytes);
      out.note = planNote(from, plan, budgetBytes, haloLayers, returnFreedMemoryWithin(kOutOfCoreDecayMs), watched);
      chunks->prepare(progress);  // a float scan's range, for --quantize and --nonfinite clamp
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
