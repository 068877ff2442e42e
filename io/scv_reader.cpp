#include "io/scv_reader.h"

#include <cstdint>
#include <cstring>
#include <fstream>

#include "io/header_text.h"
#include "io/input_error.h"
#include "io/raw_reader.h"

namespace ctvdb::io {
namespace {

constexpr std::size_t kFixedBytes = 48;

template <typename T>
T little(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if (hostEndian() == Endian::Big) swapBytes(&v, 1, sizeof v);
  return v;
}

}  // namespace

SliceSourcePtr openScv(const std::string& path, std::optional<Endian> endian) {
  const std::int64_t size = header::fileSize(path);
  unsigned char h[kFixedBytes] = {};
  std::ifstream in(path, std::ios::binary);
  if (size < static_cast<std::int64_t>(kFixedBytes) || !in.read(reinterpret_cast<char*>(h), kFixedBytes))
    throw InputError(path, "truncated header: an SCV header has at least 48 bytes, the file has " + std::to_string(size));
  const auto headerBytes = little<std::uint32_t>(h);
  const auto bits = little<std::uint32_t>(h + 8);
  ScanInfo info;
  for (int a = 0; a < 3; ++a) {
    info.dims[a] = little<std::uint32_t>(h + 12 + 4 * a);
    info.spacing[a] = little<double>(h + 24 + 8 * a);
  }
  if (headerBytes < kFixedBytes) throw InputError(path, "not an SCV file: header size " + std::to_string(headerBytes));
  if (bits == 8) info.type = VoxelType::UInt8;
  else if (bits == 16) info.type = VoxelType::UInt16;
  else throw InputError(path, "unsupported SCV bit depth " + std::to_string(bits) + " (8 or 16)");
  validateScanInfo(path, info);
  return openRawData(path, info, headerBytes, endian.value_or(Endian::Little), /*exactSize=*/true);
}

}  // namespace ctvdb::io
