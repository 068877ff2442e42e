#include "ui/cli/scan_options.h"

namespace ctvdb::cli {

void addScanOptions(CLI::App& command, sparse::ScanRequest& args) {
  command.add_option("scan", args.path, "The scan: .raw, .mhd/.mha, .nrrd/.nhdr, .tif/.tiff or a folder of TIFF slices, .vgi, .vdb")
      ->required();
  auto* raw = command.add_option_group("raw", "For headerless raw files (a name like part_512x512x300_uint16.raw gives dims and type)");
  raw->add_option("--dims", args.dims, "X Y Z")->expected(3)->allow_extra_args(false);
  raw->add_option("--type", args.type, "uint8|int16|uint16|float32");
  raw->add_option("--spacing", args.spacing, "SX SY SZ in world units (mm)")->expected(3)->allow_extra_args(false);
  raw->add_option("--endian", args.endian, "little|big")->check(CLI::IsMember({"little", "big"}));
  raw->add_option("--header-bytes", args.headerBytes, "Bytes to skip before the voxels")->check(CLI::NonNegativeNumber);
  command.add_option("--air", args.air, "Clamp values below this to the background (lossy; info says so)");
  command.add_flag("--no-cache", args.noCache, "Neither read nor write the analysis cache");
  command.add_flag("--quantize", args.quantize, "Float scans: store as uint16 (lossy; the largest error is reported)");
  command
      .add_option("--nonfinite", args.nonFinite,
                  "Float scans with NaN or Inf: refuse (default; says how many and where the first is), zero "
                  "(store 0), clamp (+Inf to the largest finite value, -Inf and NaN to the smallest); repairs "
                  "report the count")
      ->check(CLI::IsMember({"refuse", "zero", "clamp"}));
}

void addLodOption(CLI::App& command, sparse::ScanRequest& args) {
  command.add_flag("--no-lod", args.noLod,
                   "Neither build nor store the GL levels of detail (default: built with the analysis on a cache "
                   "miss and stored in the cache); a render over its atlas budget builds what it needs for itself");
}

void addMemoryBudgetOption(CLI::App& command, sparse::ScanRequest& args) {
  command
      .add_option("--memory-budget-mb", args.memoryBudgetMb,
                  "Memory for preprocessing, MiB (default: 3/4 of RAM); a larger scan is worked on in chunks")
      ->check(CLI::PositiveNumber);
}

}  // namespace ctvdb::cli
