// libFuzzer target: viewer session files (ui/panel/session.h, written on the viewer branch).
// Written against the parse function that header is to have: parseSession(text, nameForErrors),
// throwing io::InputError on a broken file, and formatSession for the round trip. Built only as
// an explicit target (fuzz_session) once ui/panel/session.h exists.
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
    if (panel::formatSession(again) != panel::formatSession(session)) std::abort();
  } catch (const io::InputError&) {
  }
  return 0;
}
