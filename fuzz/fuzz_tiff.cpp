// libFuzzer target: TIFF and BigTIFF files (libtiff underneath), then a small scan read
// through. The only allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/input_error.h"
#include "io/tiff_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input.tif", data, size);
  try {
    auto source = ctvdb::io::openTiffStack(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
