// What opening a scan takes, as a plain struct: the path, the raw parameters for headerless
// files, the ingest choices (--air, --quantize, --nonfinite), the analysis cache's choice
// (--no-cache, --no-lod) and the preprocessing memory budget. The CLI binds its options to it
// (ui/cli/scan_options.h); the viewer, the benchmarks and later the Python bindings fill it in
// themselves. No CLI11 here.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sparse/load_scan.h"
#include "sparse/scan_cache.h"

namespace ctvdb::sparse {

struct ScanRequest {
  std::string path;
  std::vector<std::int64_t> dims;    // empty, or X Y Z
  std::string type;                  // empty, or uint8|int16|uint16|float32
  std::vector<double> spacing;       // empty, or SX SY SZ
  std::string endian = "little";     // little|big: the byte order of raw voxels
  bool endianOverrides = false;      // --endian given: it replaces a header's byte order too
  std::vector<double> origin;        // empty, or OX OY OZ: replaces the file's
  std::vector<std::int64_t> crop;    // empty, or I0 J0 K0 I1 J1 K1 (inclusive)
  std::vector<double> cropWorld;     // empty, or X0 Y0 Z0 X1 Y1 Z1 (world units)
  int downsample = 1;                // the mean of N^3 blocks
  std::string series;                // DICOM SeriesInstanceUID
  std::int64_t headerBytes = 0;
  std::optional<double> air;
  bool noCache = false;
  bool noLod = false;  // the analysis does not build the levels of detail
  bool quantize = false;
  std::string nonFinite = "refuse";  // refuse|zero|clamp
  std::int64_t memoryBudgetMb = 0;   // 0: 3/4 of the machine's RAM
};

// Throws io::InputError for an unknown voxel type.
LoadOptions loadOptions(const ScanRequest& request);
// The whole scan, with a progress bar where progress is enabled (io::progressEnabled).
Volume loadVolume(const ScanRequest& request);
ScanCache scanCache(const ScanRequest& request);
std::int64_t memoryBudgetBytes(const ScanRequest& request);
// The scan within the budget: a big ctvdb .vdb out of core, anything else whole, its chunks
// planned for windows with `haloLayers` of halo. Prints the plan on stderr when it works out of core.
OpenedScan openScanWithin(const ScanRequest& request, std::int64_t haloLayers = 1);

}  // namespace ctvdb::sparse
