#include "tests/cli/cli_support.h"

#include <sys/wait.h>

#include <cstdlib>

#include "tests/test_support.h"

namespace ctvdb::test {

RunResult runCtvdb(const std::string& args, const std::string& env) {
  TempDir tmp;
  const std::string out = tmp.file("out"), err = tmp.file("err");
  const std::string cmd = "env CTVDB_QUIET=1 " + env + " " + CTVDB_EXE + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(out);
  r.err = readText(err);
  return r;
}

std::string writeRampScan(const TempDir& dir, const std::string& name) {
  const auto v = rampVolume(40, 30, 20);
  const std::string path = dir.file(name);
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}

}  // namespace ctvdb::test
