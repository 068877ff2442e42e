// Zeiss Calypso .uint16_scv and .uint8_scv volumes: a little-endian binary header (uint32
// header size, a uint32, uint32 bits per voxel, uint32 X, Y, Z; then three float64 voxel sizes
// in mm at byte 24), then the voxels, X fastest, from byte `header size` to the end.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

SliceSourcePtr openScv(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
