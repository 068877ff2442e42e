// What a test needs from the machine: a GL 4.5 context, the real scans in ../shared/data. Where
// one is missing a test skips (with the reason), unless the environment requires it: .ci/run sets
// CTVDB_REQUIRE_GL=1 and CTVDB_REQUIRE_DATA=1, and there a missing context or scan is a failure,
// so a CI with broken GL or without the data cannot pass. A test calls
//   if (!glPresent(reason)) GTEST_SKIP() << reason;
// (a failure recorded before the skip makes the test fail, not skip).
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/test_support.h"

namespace ctvdb::test {

// CTVDB_REQUIRE_GL / CTVDB_REQUIRE_DATA set to anything but "" or "0".
inline bool requiredByEnvironment(const char* variable) {
  const char* v = std::getenv(variable);
  return v && *v && std::string(v) != "0";
}

// False where no GL 4.5 context can be made (`reason` says why); a failure too when
// CTVDB_REQUIRE_GL is set.
inline bool glPresent(bool available, const std::string& reason) {
  if (available) return true;
  if (requiredByEnvironment("CTVDB_REQUIRE_GL")) ADD_FAILURE() << "CTVDB_REQUIRE_GL is set and GL is missing: " << reason;
  return false;
}

// Whether a ctvdb run failed only because it could make no GL context.
inline bool glMissingIn(int exitCode, const std::string& stderrText) {
  return exitCode != 0 && stderrText.find("OpenGL 4.5 unavailable") != std::string::npos;
}

// Whether a file of ../shared/data is there; a failure too when it is not and CTVDB_REQUIRE_DATA is set.
inline bool sharedDataPresent(const std::string& path) {
  if (fileExists(path)) return true;
  if (requiredByEnvironment("CTVDB_REQUIRE_DATA")) ADD_FAILURE() << "CTVDB_REQUIRE_DATA is set and " << path << " is missing";
  return false;
}

}  // namespace ctvdb::test
