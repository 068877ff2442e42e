// bench/gpu_check.sh (issue 18 item 6), run here on llvmpipe at a small size as the GPU machine
// would run it at 1024^3: every render mode timed with skipping on and off, the large phantom
// rendered at a budget with its peak memory, one JSON; and its bad options rejected (exit 2,
// `error: --OPTION: PROBLEM`) before anything runs. Fails where EGL is missing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

struct ScriptRun {
  int exitCode = -1;
  std::string err;
};

ScriptRun runGpuCheck(const std::string& args, const TempDir& dir) {
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string("bash ") + CTVDB_SOURCE_DIR + "/bench/gpu_check.sh " + args + " >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readText(err)};
}

TEST(GpuCheck, SmallRunTimesEveryModeAndTheLargeRenderInOneJson) {
  TempDir dir;
  const ScriptRun r = runGpuCheck(std::string("--ctvdb ") + CTVDB_EXE + " --work " + dir.file("work") +
                                      " --dims 40 --size 64 --big 48x40x32 --big-budget-mb 1 --frames 1 --out " +
                                      dir.file("check.json"),
                                  dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::ifstream in(dir.file("check.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["size"], nlohmann::json({64, 64}));
  EXPECT_EQ(j["phantom"]["dims"], nlohmann::json({40, 40, 40}));
  for (const char* mode : {"iso", "dvr", "dvr-shaded", "gm-modulated", "gm2d", "gm2d-shaded", "lh", "lh-shaded", "fs", "fs-shaded"}) {
    SCOPED_TRACE(mode);
    ASSERT_TRUE(j["render"].contains(mode));
    EXPECT_GT(j["render"][mode]["ms_skipping"].get<double>(), 0.0);
    EXPECT_GT(j["render"][mode]["ms_no_skipping"].get<double>(), 0.0);
    EXPECT_GT(j["render"][mode]["active_leaves"].get<long long>(), 0);
    EXPECT_NEAR(j["fps_skipping"][mode].get<double>(), 1000.0 / j["render"][mode]["ms_skipping"].get<double>(), 1e-6);
  }
  EXPECT_GT(j["render"]["lh_seconds"].get<double>(), 0.0);
  EXPECT_GT(j["render"]["feature_size_seconds"].get<double>(), 0.0);
  EXPECT_FALSE(j["target"]["met"].get<bool>());  // 40^3 at 64^2 is not the 1024^3 target
  const nlohmann::json& big = j["big"];
  EXPECT_EQ(big["dims"], nlohmann::json({48, 40, 32}));
  EXPECT_EQ(big["atlas_budget_mb"].get<int>(), 1);
  EXPECT_GT(big["peak_rss_mb"].get<double>(), 1.0);
  EXPECT_GT(big["render_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(fileExists(dir.file("work/big.png")));
}

TEST(GpuCheck, BadOptionsExitTwoNamingTheOptionAndWriteNothing) {
  TempDir dir;
  const std::string out = " --work " + dir.file("work") + " --out " + dir.file("check.json");
  const struct {
    std::string args, error;
  } cases[] = {{"--dims 0", "error: --dims: 0 is not a positive whole number"},
               {"--size 12a", "error: --size: 12a is not a positive whole number"},
               {"--big 12x3", "error: --big: 12x3 is not XxYxZ or none"},
               {"--frames", "error: --frames: needs a value"},
               {"--frames --dims 4", "error: --frames: needs a value"},
               {"--ctvdb " + dir.file("none"), "error: " + dir.file("none") + ": no such executable (--ctvdb)"},
               {"--bogus 1", "error: --bogus: unknown option (--help lists them)"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const ScriptRun r = runGpuCheck(out + " " + c.args, dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(c.error), std::string::npos) << r.err;
    EXPECT_FALSE(fileExists(dir.file("check.json")));
    EXPECT_FALSE(fileExists(dir.file("work")));
  }
}

}  // namespace
