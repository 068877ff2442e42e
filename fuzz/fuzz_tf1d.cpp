// libFuzzer target: the .tf1d parser. A file it accepts must give a finite lookup table, and
// writing it out and reading that back must give the same function.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/input_error.h"
#include "io/transfer_function_1d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctvdb::io;
  const std::string text(reinterpret_cast<const char*>(data), size);
  TransferFunction1D tf;
  try {
    tf = parseTransferFunction1D(text, "fuzz.tf1d");
  } catch (const InputError&) {
    return 0;
  }
  for (const auto& e : tf.lookupTable(0.0, 1000.0, 64))
    for (float c : e)
      if (!std::isfinite(c) || c < 0.0f || c > 1.0f) std::abort();
  const TransferFunction1D again = parseTransferFunction1D(formatTransferFunction1D(tf), "again.tf1d");
  if (again.space != tf.space || again.points.size() != tf.points.size()) std::abort();
  for (std::size_t i = 0; i < tf.points.size(); ++i)
    if (again.points[i].x != tf.points[i].x || again.points[i].rgba != tf.points[i].rgba) std::abort();
  return 0;
}
