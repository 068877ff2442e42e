// Runs the ctvdb executable from tests and captures what it prints.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace ctvdb::test {

struct RunResult {
  int exitCode = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `ctvdb ARGS` through the shell (ARGS is a shell fragment), with CTVDB_QUIET=1 and any
// extra environment assignments in `env` (e.g. "XDG_CACHE_HOME=/tmp/x").
RunResult runCtvdb(const std::string& args, const std::string& env = "");

// The 40x30x20 uint16 ramp (rampVolume) as a headerless raw file whose name gives its dims and
// type, so ctvdb reads it without --dims: DIR/NAME.
std::string writeRampScan(const TempDir& dir, const std::string& name = "part_40x30x20_uint16.raw");

// The bad-input contract (README, Commands): exit code 2 and `error: WHAT` on stderr, WHAT being
// "FILE: PROBLEM" for a file, "--OPTION: PROBLEM" (or CLI11's "--OPTION is required", ...) for an option.
inline void expectBadInput(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("error: " + what), std::string::npos) << "no \"error: " << what << "\" in: " << r.err;
}

}  // namespace ctvdb::test
