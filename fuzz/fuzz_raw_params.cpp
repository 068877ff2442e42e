// libFuzzer target: the raw reader's parameters. The first line is a file name (dims and type
// from names like scan_256x256x128_uint8.raw); the next 40 bytes, when present, are explicit
// options (dims, header bytes, type, endian) as the command line would pass them; the rest is the
// file's content. Only io::InputError may come out, and a scan it accepts is read through.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz/fuzz_support.h"
#include "io/input_error.h"
#include "io/raw_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctvdb::io;
  const std::uint8_t* nl = static_cast<const std::uint8_t*>(std::memchr(data, '\n', size));
  const std::size_t nameLen = nl ? static_cast<std::size_t>(nl - data) : size;
  std::string name(reinterpret_cast<const char*>(data), std::min<std::size_t>(nameLen, 200));
  for (char& c : name)
    if (c == '/' || c == '\0') c = '_';
  std::array<std::int64_t, 3> dims{};
  VoxelType type{};
  parseRawFileName("some/folder/" + name, &dims, &type);
  std::size_t at = nl ? nameLen + 1 : size;
  RawOptions options;
  if (size - at >= 40) {
    std::int64_t v[4];
    std::memcpy(v, data + at, sizeof v);
    if (v[0] || v[1] || v[2]) options.dims = std::array<std::int64_t, 3>{v[0], v[1], v[2]};
    options.headerBytes = v[3];
    const std::uint8_t t = data[at + 32];
    if (t % 5) options.type = static_cast<VoxelType>(t % 5 - 1);
    options.endian = data[at + 33] & 1 ? Endian::Big : Endian::Little;
    at += 40;
  }
  if (name.empty() || name == "." || name == "..") name = "x.raw";
  const std::string path = ctvdb::fuzz::writeInput(name, data + at, size - at);
  try {
    auto source = openRaw(path, options);
    ctvdb::fuzz::readAll(*source);
  } catch (const InputError&) {
  }
  return 0;
}
