// libFuzzer target: one DICOM file (DCMTK parses it; ctvdb's series grouping, slice ordering,
// rescale and frame decoding run on what it finds), then a small scan read through. The only
// allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/dicom_reader.h"
#include "io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input.dcm", data, size);
  try {
    auto source = ctvdb::io::openDicom(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
