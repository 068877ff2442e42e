// libFuzzer target: VGSTUDIO .vgl project (gzip-compressed XML, or plain bytes), then a small scan read
// through. The only allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/input_error.h"
#include "io/vgl_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input.vgl", data, size);
  try {
    auto source = ctvdb::io::openVgl(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
