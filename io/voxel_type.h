// The voxel types a scan can have on disk, and how ctvdb names them.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ctvdb::io {

enum class VoxelType { UInt8, Int16, UInt16, Float32 };

std::size_t bytesPerVoxel(VoxelType type);
// "uint8", "int16", "uint16", "float32".
const char* toString(VoxelType type);
// Accepts the names above and the common aliases (uchar, ushort, short, float, u8, u16, i16, f32).
std::optional<VoxelType> parseVoxelType(std::string_view name);

enum class Endian { Little, Big };
Endian hostEndian();

// Swaps each element of `count` elements of `elementBytes` bytes in place.
void swapBytes(void* data, std::size_t count, std::size_t elementBytes);

}  // namespace ctvdb::io
