// Crop and downsample on load (--crop, --crop-world, --downsample): a SliceSource over another
// one that hands out only the box of voxels asked for, each the mean of an N^3 block, slice by
// slice as it reads, so an 8 GB file cropped to 1 GB never needs more than the 1 GB (and one
// slice of the file, plus one output slice of sums).
//
// The box is inclusive: --crop 0 0 0 99 99 49 keeps 100x100x50 voxels. --crop-world X0 Y0 Z0 X1
// Y1 Z1 keeps the voxels whose centres lie inside that world box. Downsampling by N makes
// ceil(size / N) voxels along each axis; each is the mean of its block, the blocks at the far
// edges holding fewer voxels. Integer types keep their type: the mean is rounded to the nearest
// integer, halves up (floor(sum / count + 1/2), exactly, in integers); float32 voxels are the
// mean computed in double. Spacing becomes N times the spacing; the origin moves to the centre of
// the first block.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

struct Subvolume {
  std::optional<std::array<std::int64_t, 6>> crop;  // I0 J0 K0 I1 J1 K1, voxel indices, inclusive
  std::optional<std::array<double, 6>> cropWorld;   // X0 Y0 Z0 X1 Y1 Z1, world units
  int downsample = 1;                               // N: the mean of N^3 blocks
  bool active() const { return crop || cropWorld || downsample != 1; }
};

// The inclusive index box of `sub` in a scan described by `info` (the whole scan without a crop).
// Throws InputError(path, ...) for a box that is empty, reversed or outside the scan, for both
// crops at once, or for N < 1.
struct IndexBox {
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};
IndexBox subvolumeBox(const std::string& path, const ScanInfo& info, const Subvolume& sub);

// "crop 10 0 0 99 63 63, downsample 2" (the resolved index box), for info, the cache key and the
// .vdb metadata.
std::string describeSubvolume(const IndexBox& box, int downsample);

// `source` cropped and downsampled; `source` itself when `sub` is not active.
SliceSourcePtr openSubvolume(SliceSourcePtr source, const Subvolume& sub);

}  // namespace ctvdb::io
