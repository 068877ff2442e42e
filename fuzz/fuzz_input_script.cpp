// libFuzzer target: the viewer's input scripts (ui/panel/input_script.h). parseInputScript throws
// io::InputError on a broken script; every event it accepts must format to a line that parses
// back to the same event.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/input_error.h"
#include "ui/panel/input_script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctvdb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (auto event : panel::parseInputScript(text, "fuzz.script")) {
      const auto again = panel::parseInputScript(panel::formatScriptEvent(event), "again.script");
      if (again.size() != 1) std::abort();
      event.line = again[0].line;
      if (!(again[0] == event)) std::abort();
    }
  } catch (const io::InputError&) {
  }
  return 0;
}
