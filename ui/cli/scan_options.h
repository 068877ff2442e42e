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
  bool noLod = false;  // the analysis does not build the levels of detail
  bool quantize = false;
  std::string nonFinite = "refuse";  // refuse|zero|clamp
  std::int64_t memoryBudgetMb = 0;  // 0: 3/4 of the machine's RAM
};

void addScanOptions(CLI::App& command, ScanArgs& args);
sparse::LoadOptions loadOptions(const ScanArgs& args);
sparse::Volume loadVolume(const ScanArgs& args);
sparse::ScanCache scanCache(const ScanArgs& args);
// --no-lod on commands that analyse a scan: a cache miss does not build and store the coarser
// levels of detail (they are built when a render needs them instead).
void addLodOption(CLI::App& command, ScanArgs& args);
// --memory-budget-mb on commands that preprocess within a budget.
void addMemoryBudgetOption(CLI::App& command, ScanArgs& args);
std::int64_t memoryBudgetBytes(const ScanArgs& args);
// The scan within the budget: a big ctvdb .vdb out of core, anything else whole. Prints the
// plan on stderr when it works out of core.
sparse::OpenedScan openScanWithin(const ScanArgs& args);

// Quiet mode for tests and scripts: no progress bars.
bool progressEnabled();

}  // namespace ctvdb::cli
