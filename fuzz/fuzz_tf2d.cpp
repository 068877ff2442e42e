// libFuzzer target: the .tf2d parser (thesis Listing 3.1). A file it accepts must give a finite
// lookup table in [0,1], and writing it out and reading that back must give the same function.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/input_error.h"
#include "io/transfer_function_2d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctvdb::io;
  const std::string text(reinterpret_cast<const char*>(data), size);
  TransferFunction2D tf;
  try {
    tf = parseTransferFunction2D(text, "fuzz.tf2d");
  } catch (const InputError&) {
    return 0;
  }
  // The LUT costs 64k evaluations a widget: only for small functions, to keep the fuzzer fast.
  if (tf.widgets.size() <= 4)
    for (const auto& e : tf.lookupTable())
      for (float c : e)
        if (!std::isfinite(c) || c < 0.0f || c > 1.0f) std::abort();
  const TransferFunction2D again = parseTransferFunction2D(formatTransferFunction2D(tf), "again.tf2d");
  if (!(again == tf)) std::abort();
  return 0;
}
