#include "ui/cli/scan_options.h"

namespace ctvdb::cli {

void addScanOptions(CLI::App& command, sparse::ScanRequest& args) {
  command
      .add_option("scan", args.path,
                  "The scan: .raw, .mhd/.mha, .nrrd/.nhdr, .tif/.tiff or a folder of TIFF slices, DICOM (.dcm, DICOMDIR "
                  "or a folder), a SkyScan _rec.log or its folder, .xtekct/.xtekVolume, .vgi, .vgl, .nsihdr, "
                  ".uint16_scv, .vdb")
      ->required();
  auto* raw = command.add_option_group("raw", "For headerless raw files (a name like part_512x512x300_uint16.raw gives dims and type)");
  raw->add_option("--dims", args.dims, "X Y Z")->expected(3)->allow_extra_args(false);
  raw->add_option("--type", args.type, "uint8|int16|uint16|float32");
  raw->add_option("--header-bytes", args.headerBytes, "Bytes to skip before the voxels")->check(CLI::NonNegativeNumber);
  auto* geometry = command.add_option_group("geometry", "Override what the file says (any format read from its reader)");
  geometry->add_option("--spacing", args.spacing, "SX SY SZ in world units (mm): replaces the file's voxel size")
      ->expected(3)
      ->allow_extra_args(false);
  geometry->add_option("--origin", args.origin, "OX OY OZ: the world position of voxel (0,0,0)'s centre")
      ->expected(3)
      ->allow_extra_args(false);
  geometry
      ->add_option("--endian", args.endian,
                   "little|big: the byte order of raw voxels (default little; replaces a header's; TIFF, DICOM and "
                   "slice images record their own)")
      ->check(CLI::IsMember({"little", "big"}))
      ->each([&args](const std::string&) { args.endianOverrides = true; });
  auto* sub = command.add_option_group("subvolume", "Crop and downsample while reading (streamed: only the result is held)");
  sub->add_option("--crop", args.crop, "I0 J0 K0 I1 J1 K1: keep voxels I0..I1, J0..J1, K0..K1 (inclusive)")
      ->expected(6)
      ->allow_extra_args(false);
  sub->add_option("--crop-world", args.cropWorld, "X0 Y0 Z0 X1 Y1 Z1: keep the voxels whose centres are in this world box")
      ->expected(6)
      ->allow_extra_args(false);
  sub->add_option("--downsample", args.downsample,
                  "N: each voxel the mean of an N^3 block (integers rounded half up); spacing times N")
      ->check(CLI::PositiveNumber);
  command.add_option("--series", args.series, "DICOM: the SeriesInstanceUID to read (default: the series with the most slices)");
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
