// `ctvdb bench ingest --json`: the figures it reports (the first ingest, and a second one into the
// memory the first tree gave back), and the allocator the executable runs on
// (jemalloc with transparent huge pages where the build found it, CMakeLists.txt; MALLOC_CONF in
// the environment overrides ui/cli/main.cpp's setting).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "tests/cli/cli_support.h"

namespace ctvdb::test {
namespace {

nlohmann::json ingestJson(const std::string& scan, const std::string& env = "") {
  const RunResult r = runCtvdb("bench ingest " + scan + " --no-cache --json", env);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(IngestBench, ReportsSpeedFaultsPeakAndTheAllocator) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const nlohmann::json j = ingestJson(scan);
  EXPECT_EQ(j["dense_bytes"].get<double>(), 40.0 * 30 * 20 * 2);
  EXPECT_GT(j["ingest_MB_per_s"].get<double>(), 0.0);
  EXPECT_GT(j["tree_bytes"].get<double>(), 0.0);
  EXPECT_GE(j["ingest_minor_page_faults"].get<double>(), 0.0);
  EXPECT_GE(j["peak_rss_bytes"].get<double>(), j["baseline_rss_bytes"].get<double>());
  // The second ingest, into the memory the first one's tree gave back: the same scan.
  const nlohmann::json& reused = j["reused"];
  EXPECT_GT(reused["ingest_MB_per_s"].get<double>(), 0.0);
  EXPECT_GE(reused["peak_rss_bytes"].get<double>(), j["peak_rss_bytes"].get<double>());
  EXPECT_GT(reused["peak_over_tree"].get<double>(), 0.0);
  EXPECT_NEAR(reused["ingest_MB_per_s_over_first"].get<double>(),
              reused["ingest_MB_per_s"].get<double>() / j["ingest_MB_per_s"].get<double>(), 1e-9);
#ifdef CTVDB_WITH_JEMALLOC
  EXPECT_EQ(j["allocator"], "jemalloc, thp always");
  EXPECT_EQ(ingestJson(scan, "MALLOC_CONF=thp:never")["allocator"], "jemalloc, thp never");
#else
  EXPECT_EQ(j["allocator"], "not jemalloc");
#endif
}

}  // namespace
}  // namespace ctvdb::test
