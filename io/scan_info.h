// What a reader knows about a scan before it reads the voxels.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "io/source_metadata.h"
#include "io/voxel_type.h"

namespace ctvdb::io {

struct ScanInfo {
  std::array<std::int64_t, 3> dims{0, 0, 0};  // X, Y, Z; X varies fastest in the file.
  VoxelType type = VoxelType::UInt8;
  std::array<double, 3> spacing{1.0, 1.0, 1.0};  // world units per voxel
  std::array<double, 3> origin{0.0, 0.0, 0.0};   // world position of voxel (0,0,0)'s centre
  std::string units = "mm";
  // "" or how the voxels were cut from the file ("crop 10 0 0 99 63 63, downsample 2"; io/subvolume.h).
  std::string subvolume;
  SourceMetadata source;  // what the scanner's software recorded (io/source_metadata.h)

  std::int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
  std::int64_t sliceVoxels() const { return dims[0] * dims[1]; }
  std::int64_t sliceBytes() const { return sliceVoxels() * static_cast<std::int64_t>(bytesPerVoxel(type)); }
  std::int64_t totalBytes() const { return voxelCount() * static_cast<std::int64_t>(bytesPerVoxel(type)); }
};

// Throws InputError(file, ...) unless every dimension is positive, at most 2^31-1 - 8 (so leaf
// coordinates fit OpenVDB's int32 Coord), and the byte count fits int64. Spacing must be finite and > 0.
void validateScanInfo(const std::string& file, const ScanInfo& info);

// "256x256x128", for messages.
std::string dimsString(const std::array<std::int64_t, 3>& dims);

}  // namespace ctvdb::io
