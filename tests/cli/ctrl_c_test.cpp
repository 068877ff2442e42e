// Ctrl-C on the command line (ui/cli/main.cpp): the first SIGINT (or SIGTERM) asks the work to
// stop at its next check; the command says so, ends with "cancelled" and exit code 128 + the
// signal (130, 143), and writes nothing. The job is a render of half a minute on two cores (a few seconds on many), so
// the signal, sent once the process has installed its handler, always falls within the work: if
// the work did not stop, the PNG would be written and the exit code 0.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

// The process's command name and whether it has a handler for `sig` (/proc/PID/status: Name,
// and SigCgt, the caught signals' mask in hex, bit sig - 1).
bool catches(pid_t pid, int sig, const std::string& name) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line, procName;
  unsigned long long caught = 0;
  while (std::getline(status, line)) {
    if (line.rfind("Name:", 0) == 0) std::istringstream(line.substr(5)) >> procName;
    if (line.rfind("SigCgt:", 0) == 0) caught = std::stoull(line.substr(7), nullptr, 16);
  }
  return procName == name && (caught >> (sig - 1) & 1) != 0;
}

struct Interrupted {
  int exitCode = -1;  // -1: ended by a signal, or never caught it
  std::string err;
};

// Starts `ctvdb ARGS` (stderr to errPath), sends `sig` once its handler is in place, waits for it.
Interrupted runAndInterrupt(const std::string& args, int sig, const std::string& errPath) {
  const std::string cmd = "exec env CTVDB_QUIET=1 " + std::string(CTVDB_EXE) + " " + args + " >/dev/null 2>" + errPath;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Interrupted r;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool ready = false;
  while (!(ready = catches(pid, sig, "ctvdb")) && std::chrono::steady_clock::now() < end) {
    if (int status; ::waitpid(pid, &status, WNOHANG) == pid) return r;  // ended before the signal
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, ready ? sig : SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (ready && WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  r.err = readText(errPath);
  return r;
}

TEST(CtrlC, StopsALongCommandWithExitCode128PlusTheSignalAndNothingWritten) {
  TempDir scanDir, outDir;
  const std::string scan = scanDir.file("casting.mhd");
  ASSERT_EQ(runCtvdb("phantom " + scan + " --dims 128 128 128 --seed 4").exitCode, 0);
  const std::string png = outDir.file("frame.png");
  const std::string render = "render " + scan + " --no-cache --size 4096 4096 --step 0.1 --out " + png;
  for (int sig : {SIGINT, SIGTERM}) {
    const Interrupted r = runAndInterrupt(render, sig, scanDir.file("stderr.txt"));
    EXPECT_EQ(r.exitCode, sig == SIGINT ? 130 : 143) << "signal " << sig << ": " << r.err;
    EXPECT_NE(r.err.find("interrupted: stopping at the next check (Ctrl-C again to quit at once)"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("\ncancelled\n"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("wrote"), std::string::npos) << r.err;
    EXPECT_FALSE(fileExists(png));
  }
  // The output folder holds nothing, no temporary either.
  EXPECT_TRUE(std::filesystem::is_empty(outDir.path()));
}

}  // namespace
