#include "io/voxel_type.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>

namespace ctvdb::io {

std::size_t bytesPerVoxel(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return 1;
    case VoxelType::Int16: return 2;
    case VoxelType::UInt16: return 2;
    case VoxelType::Float32: return 4;
  }
  return 0;
}

const char* toString(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Float32: return "float32";
  }
  return "?";
}

std::optional<VoxelType> parseVoxelType(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "uint8" || s == "u8" || s == "uchar" || s == "unsigned char") return VoxelType::UInt8;
  if (s == "int16" || s == "i16" || s == "short" || s == "signed short") return VoxelType::Int16;
  if (s == "uint16" || s == "u16" || s == "ushort" || s == "unsigned short") return VoxelType::UInt16;
  if (s == "float32" || s == "f32" || s == "float") return VoxelType::Float32;
  return std::nullopt;
}

Endian hostEndian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1 ? Endian::Little : Endian::Big;
}

void swapBytes(void* data, std::size_t count, std::size_t elementBytes) {
  auto* p = static_cast<unsigned char*>(data);
  if (elementBytes <= 1) return;
  for (std::size_t i = 0; i < count; ++i, p += elementBytes) std::reverse(p, p + elementBytes);
}

}  // namespace ctvdb::io
