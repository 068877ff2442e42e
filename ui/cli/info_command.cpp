// ctvdb info SCAN [--json]: what the scan is and what the tree costs.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "sparse/lod_level.h"
#include "sparse/scan_info_json.h"
#include "ui/cli/commands.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

std::string megabytes(std::int64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f MB", bytes / 1e6);
  return buf;
}

void printLevels(const sparse::Volume& v, const sparse::ScanCache& cache) {
  std::string line;
  for (const auto& l : sparse::lodLevels(v.scan().dims)) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%s%d: %lldx%lldx%lld (%lld bricks%s)", line.empty() ? "" : ", ", l.level,
                  (long long)l.dims[0], (long long)l.dims[1], (long long)l.dims[2], (long long)l.bricks,
                  l.level > 0 && sparse::lodLevelCached(v, cache, l.level) ? ", cached" : "");
    line += buf;
  }
  std::printf("levels       %s (GL levels of detail, bricks of 32^3)\n", line.c_str());
}

void printSource(const io::SourceMetadata& source, bool showPersonal) {
  int hidden = 0;
  for (const auto& f : source.fields) {
    if (f.personal && !showPersonal) ++hidden;
    else std::printf("source       %s: %s\n", f.key.c_str(), f.value.c_str());
  }
  if (hidden) std::printf("source       %d personal fields hidden (--show-personal shows them)\n", hidden);
}

void printHuman(const sparse::Volume& v, bool showPersonal) {
  const auto& info = v.info();
  const auto& s = info.scan;
  std::printf("scan         %s (%s)\n", info.sourcePath.c_str(), info.sourceFormat.c_str());
  std::printf("dims         %lld x %lld x %lld (%lld voxels)\n", (long long)s.dims[0], (long long)s.dims[1],
              (long long)s.dims[2], (long long)s.voxelCount());
  std::printf("type         %s, stored as %s", io::toString(s.type), sparse::toString(info.storage));
  if (info.offset != 0) std::printf(" with offset %+g (lossless)", info.offset);
  std::printf("\nspacing      %g %g %g %s\n", s.spacing[0], s.spacing[1], s.spacing[2], s.units.c_str());
  std::printf("origin       %g %g %g\n", s.origin[0], s.origin[1], s.origin[2]);
  if (!s.subvolume.empty()) std::printf("subvolume    %s\n", s.subvolume.c_str());
  std::printf("values       %g .. %g (background %g)\n", info.minValue, info.maxValue, v.background());
  std::printf("blocks       %lld of 8^3: %lld leaves, %lld constant tiles, %lld background\n", (long long)v.blockCount(),
              (long long)v.leafCount(), (long long)v.tileBlockCount(),
              (long long)(v.blockCount() - v.leafCount() - v.tileBlockCount()));
  std::printf("memory       %s in the tree, %s dense (%.2fx)\n", megabytes(v.memoryBytes()).c_str(),
              megabytes(v.denseBytes()).c_str(), v.denseBytes() ? double(v.memoryBytes()) / v.denseBytes() : 0.0);
  if (info.airBelow) std::printf("LOSSY        values below %g were clamped to the background (--air)\n", *info.airBelow);
  if (info.quantizationError)
    std::printf("LOSSY        quantized to uint16 in steps of %.6g: largest error %.6g (--quantize)\n", info.scale,
                *info.quantizationError);
  if (!v.lossy()) std::printf("lossless     yes\n");
  printSource(s.source, showPersonal);
}

}  // namespace

void addInfoCommand(CLI::App& app) {
  auto args = std::make_shared<sparse::ScanRequest>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("info", "Print a scan's dims, type, spacing, value range, leaves and memory");
  addScanOptions(*cmd, *args);
  auto personal = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print one JSON object");
  cmd->add_flag("--show-personal", *personal,
                "Show the personal fields of the source metadata (DICOM patient name, ID, birth date, operators)");
  cmd->callback([args, json, personal] {
    const sparse::Volume v = sparse::loadVolume(*args);
    const sparse::ScanCache cache = sparse::scanCache(*args);
    if (*json) {
      nlohmann::json j = sparse::scanInfoJson(v, *personal);
      j["levels"] = sparse::lodLevelsJson(v, cache);
      std::cout << j.dump(2) << std::endl;
    } else {
      printHuman(v, *personal);
      printLevels(v, cache);
    }
  });
}

}  // namespace ctvdb::cli
