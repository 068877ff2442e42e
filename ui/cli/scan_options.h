// The options every command that reads a scan shares: raw parameters, --air, --no-cache.
#pragma once
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "sparse/load_scan.h"
#include "sparse/scan_cache.h"

namespace ctvdb::cli {

struct ScanArgs {
  std::string path;
  std::vector<std::int64_t> dims;
  std::string type;
  std::vector<double> spacing;
  std::string endian = "little";
  std::int64_t headerBytes = 0;
  std::optional<double> air;
  bool noCache = false;
  bool quantize = false;
  std::string nonFinite = "refuse";  // refuse|zero|clamp
};

void addScanOptions(CLI::App& command, ScanArgs& args);
sparse::LoadOptions loadOptions(const ScanArgs& args);
sparse::Volume loadVolume(const ScanArgs& args);
sparse::ScanCache scanCache(const ScanArgs& args);

// Quiet mode for tests and scripts: no progress bars.
bool progressEnabled();

}  // namespace ctvdb::cli
