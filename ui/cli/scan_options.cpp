#include "ui/cli/scan_options.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

#include "io/input_error.h"
#include "sparse/memory_budget.h"

namespace ctvdb::cli {

void addScanOptions(CLI::App& command, ScanArgs& args) {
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

sparse::LoadOptions loadOptions(const ScanArgs& args) {
  sparse::LoadOptions o;
  if (!args.dims.empty()) o.raw.dims = std::array<std::int64_t, 3>{args.dims[0], args.dims[1], args.dims[2]};
  if (!args.type.empty()) {
    o.raw.type = io::parseVoxelType(args.type);
    if (!o.raw.type) throw io::InputError(args.path, "unsupported voxel type \"" + args.type + "\" (uint8, int16, uint16, float32)");
  }
  if (!args.spacing.empty()) o.raw.spacing = {args.spacing[0], args.spacing[1], args.spacing[2]};
  o.raw.endian = args.endian == "big" ? io::Endian::Big : io::Endian::Little;
  o.raw.headerBytes = args.headerBytes;
  o.ingest.airBelow = args.air;
  o.ingest.quantize = args.quantize;
  using NF = sparse::IngestOptions::NonFinite;
  o.ingest.nonFinite = args.nonFinite == "zero" ? NF::Zero : args.nonFinite == "clamp" ? NF::Clamp : NF::Refuse;
  return o;
}

bool progressEnabled() {
  const char* quiet = std::getenv("CTVDB_QUIET");
  return !(quiet && *quiet && std::string(quiet) != "0") && ::isatty(2);
}

sparse::Volume loadVolume(const ScanArgs& args) {
  io::ProgressBar progress(progressEnabled());
  return sparse::loadScan(args.path, loadOptions(args), &progress);
}

sparse::ScanCache scanCache(const ScanArgs& args) { return sparse::ScanCache(!args.noCache, !args.noLod); }

void addLodOption(CLI::App& command, ScanArgs& args) {
  command.add_flag("--no-lod", args.noLod,
                   "Do not build the GL levels of detail with the analysis (default: built on a cache miss and "
                   "stored in the cache; a render over its atlas budget builds what it needs)");
}

void addMemoryBudgetOption(CLI::App& command, ScanArgs& args) {
  command
      .add_option("--memory-budget-mb", args.memoryBudgetMb,
                  "Memory for preprocessing, MiB (default: 3/4 of RAM); a larger scan is worked on in chunks")
      ->check(CLI::PositiveNumber);
}

std::int64_t memoryBudgetBytes(const ScanArgs& args) { return sparse::memoryBudgetBytes(args.memoryBudgetMb); }

sparse::OpenedScan openScanWithin(const ScanArgs& args) {
  io::ProgressBar progress(progressEnabled());
  sparse::OpenedScan s = sparse::openScanWithin(args.path, loadOptions(args), memoryBudgetBytes(args), &progress);
  if (!s.note.empty()) std::fprintf(stderr, "%s\n", s.note.c_str());
  return s;
}

}  // namespace ctvdb::cli
