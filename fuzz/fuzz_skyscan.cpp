// libFuzzer target: SkyScan _rec.log (slice images named by it: input_rec00000000.bmp...), then a small scan read
// through. The only allowed failure is io::InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "io/input_error.h"
#include "io/skyscan_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ctvdb::fuzz::writeInput("input_rec.log", data, size);
  try {
    auto source = ctvdb::io::openSkyScan(path);
    ctvdb::fuzz::readAll(*source);
  } catch (const ctvdb::io::InputError&) {
  }
  return 0;
}
