// `ctvdb bench lh --json`: the headline time is the median of its five timed runs, which it lists,
// and the M voxels/s follow from it; the scalar lanes' runs beside them, with the same values; the
// accuracy table has a row per step and step limit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/cli/cli_support.h"

namespace ctvdb::test {
namespace {

TEST(LhBench, HeadlineIsTheMedianOfItsRuns) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const RunResult r = runCtvdb("bench lh " + scan + " --no-cache --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<double> runs = j["lh_seconds_each_run"].get<std::vector<double>>();
  ASSERT_EQ(runs.size(), 5u);
  for (double s : runs) EXPECT_GT(s, 0.0);
  std::sort(runs.begin(), runs.end());
  EXPECT_EQ(j["lh_seconds"].get<double>(), runs[2]);
  EXPECT_NEAR(j["lh_Mvoxels_per_s"].get<double>(), 40.0 * 30 * 20 / runs[2] / 1e6, 1e-9);
  EXPECT_EQ(j["accuracy_table"].size(), 12u);  // steps 0.25, 0.5, 1 x limits 4, 8, 16, 32
  const nlohmann::json& scalar = j["scalar_lanes"];
  std::vector<double> scalarRuns = scalar["seconds_each_run"].get<std::vector<double>>();
  ASSERT_EQ(scalarRuns.size(), 5u);
  std::sort(scalarRuns.begin(), scalarRuns.end());
  EXPECT_EQ(scalar["seconds"].get<double>(), scalarRuns[2]);
  EXPECT_NEAR(scalar["speedup_of_the_headline"].get<double>(), scalarRuns[2] / runs[2], 1e-12);
  EXPECT_TRUE(scalar["same_values"].get<bool>());
#if defined(__x86_64__)
  EXPECT_TRUE(j["vector_lanes"].get<bool>());
#endif
}

}  // namespace
}  // namespace ctvdb::test
