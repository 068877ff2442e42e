// libFuzzer target: Nikon .xtekct INI header with a .vol beside it, then a small scan read
// through. The only allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/input_error.h"
#include "io/nikon_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input.xtekct", data, size);
  try {
    auto source = ctvdb::io::openNikon(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
