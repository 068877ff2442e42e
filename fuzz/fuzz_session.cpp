// libFuzzer target: viewer session files (ui/panel/session.h, written on the viewer branch).
// parseSession(text, nameForErrors) throws io::InputError on a broken file; what it accepts must
// survive formatSession and parseSession unchanged (Session::operator== compares every saved
// field). Built only as an explicit target (fuzz_session) once ui/panel/session.h exists.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/input_error.h"
#include "ui/panel/session.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctvdb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto session = panel::parseSession(text, "fuzz.session");
    // What it accepted must survive writing and reading back.
    const auto again = panel::parseSession(panel::formatSession(session), "again.session");
    if (!(again == session)) std::abort();
  } catch (const io::InputError&) {
  }
  return 0;
}
