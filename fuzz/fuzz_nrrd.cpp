// libFuzzer target: the nrrd header parser and, for small scans, its data path. Every input is a
// header file (with any attached data); the only allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/nrrd_reader.h"
#include "io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input.nrrd", data, size);
  try {
    auto source = ctvdb::io::openNrrd(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
