// Runs the ctvdb executable from tests and captures what it prints.
#pragma once
#include <string>

namespace ctvdb::test {

struct RunResult {
  int exitCode = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `ctvdb ARGS` through the shell (ARGS is a shell fragment), with CTVDB_QUIET=1 and any
// extra environment assignments in `env` (e.g. "XDG_CACHE_HOME=/tmp/x").
RunResult runCtvdb(const std::string& args, const std::string& env = "");

}  // namespace ctvdb::test
