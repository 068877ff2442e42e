// Levels of detail built at ingest (issue 7): the first analysis of a scan (histogram, pores, lh,
// render, view) stores every coarser level in the cache (a later one the levels still missing); a later render loads them and builds
// none (stderr says so, and the level files are not written again); `info` lists them as cached;
// --no-lod and --no-cache store none; `convert` stores them for the .vdb it writes; the out-of-core
// analysis stores them too.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"
#include "tests/prerequisites.h"

using namespace ctvdb::test;
namespace fs = std::filesystem;

namespace {

// 100 x 90 x 70: levels 1 (50 x 45 x 35) and 2 (25 x 23 x 18, one brick).
std::string makePhantom(const TempDir& dir, const std::string& name = "p.mhd") {
  const std::string mhd = dir.file(name);
  const RunResult r = runCtvdb("phantom " + mhd + " --dims 100 90 70 --seed 5");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return mhd;
}

// The level files of SCAN's cache beside it (SCAN.ctvdb-cache.lodL-HASH.vdb), by level.
std::vector<std::string> levelFiles(const std::string& scan, int level) {
  std::vector<std::string> out;
  const fs::path p(scan);
  const std::string prefix = p.filename().string() + ".ctvdb-cache.lod" + std::to_string(level) + "-";
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path().string());
  return out;
}

// A failure too where CTVDB_REQUIRE_GL is set (tests/prerequisites.h).
bool glUnavailable(const RunResult& r) { return !glPresent(!glMissingIn(r.exitCode, r.err), r.err); }

}  // namespace

TEST(LodCacheCommand, RenderAfterHistogramUsesTheCachedLevels) {
  TempDir dir;
  const std::string scan = makePhantom(dir);
  RunResult r = runCtvdb("histogram " + scan + " --out " + dir.file("h"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("stored 2 levels of detail in the cache"), std::string::npos) << r.err;
  ASSERT_EQ(levelFiles(scan, 1).size(), 1u);
  ASSERT_EQ(levelFiles(scan, 2).size(), 1u);
  EXPECT_TRUE(levelFiles(scan, 3).empty());  // level 2 is one brick: the last
  const auto l1 = levelFiles(scan, 1)[0], l2 = levelFiles(scan, 2)[0];
  const auto t1 = fs::last_write_time(l1), t2 = fs::last_write_time(l2);
  r = runCtvdb("info " + scan);
  EXPECT_NE(r.out.find("1: 50x45x35 (8 bricks, cached), 2: 25x23x18 (1 bricks, cached)"), std::string::npos) << r.out;
  // A second analysis finds everything cached and stores nothing.
  r = runCtvdb("histogram " + scan + " --out " + dir.file("h"));
  EXPECT_NE(r.err.find("from the cache"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("levels of detail"), std::string::npos) << r.err;
  // A budget of one slot: every active brick at level 2, read from the cache, nothing built.
  r = runCtvdb("render " + scan + " --size 64 48 --atlas-budget-mb 0.05 --out " + dir.file("r.png"));
  if (glUnavailable(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("levels of detail: 1..2 from the cache"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("levels of detail: built"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at level 2 (4x)"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(l1), t1);
  EXPECT_EQ(fs::last_write_time(l2), t2);
}

TEST(LodCacheCommand, NoLodAndNoCacheStoreNoLevels) {
  TempDir dir;
  const std::string scan = makePhantom(dir);
  RunResult r = runCtvdb("histogram --no-cache " + scan + " --out " + dir.file("h"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(scan + ".ctvdb-cache"));
  EXPECT_TRUE(levelFiles(scan, 1).empty());
  r = runCtvdb("histogram --no-lod " + scan + " --out " + dir.file("h"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(scan + ".ctvdb-cache"));
  EXPECT_TRUE(levelFiles(scan, 1).empty());
  EXPECT_NE(runCtvdb("info " + scan).out.find("1: 50x45x35 (8 bricks), 2: 25x23x18 (1 bricks)"), std::string::npos);
  // The next analysis without --no-lod finds the histograms cached and builds the missing levels.
  r = runCtvdb("histogram " + scan + " --out " + dir.file("h"));
  EXPECT_NE(r.err.find("from the cache"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stored 2 levels of detail"), std::string::npos) << r.err;
  for (int l : {1, 2}) fs::remove(levelFiles(scan, l).at(0));
  // A render --no-lod over its budget builds what it needs for itself and stores nothing (issue 14);
  // the same render without --no-lod stores them (its analysis builds the missing levels).
  r = runCtvdb("render --no-lod " + scan + " --size 64 48 --atlas-budget-mb 0.05 --out " + dir.file("r.png"));
  if (glUnavailable(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("levels of detail: built 1..2 (not stored: --no-cache or --no-lod)"), std::string::npos) << r.err;
  EXPECT_TRUE(levelFiles(scan, 1).empty());
  EXPECT_TRUE(levelFiles(scan, 2).empty());
  r = runCtvdb("render " + scan + " --size 64 48 --atlas-budget-mb 0.05 --out " + dir.file("r.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("stored 2 levels of detail"), std::string::npos) << r.err;
  EXPECT_EQ(levelFiles(scan, 1).size(), 1u);
  EXPECT_EQ(levelFiles(scan, 2).size(), 1u);
}

TEST(LodCacheCommand, ConvertStoresTheLevelsForTheVdbItWrites) {
  TempDir dir;
  const std::string scan = makePhantom(dir);
  const std::string vdb = dir.file("p.vdb");
  RunResult r = runCtvdb("convert " + scan + " " + vdb);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("stored the analysis and 2 levels of detail in the cache of " + vdb), std::string::npos) << r.err;
  EXPECT_EQ(levelFiles(vdb, 1).size(), 1u);
  EXPECT_EQ(levelFiles(vdb, 2).size(), 1u);
  EXPECT_NE(runCtvdb("info " + vdb).out.find("2: 25x23x18 (1 bricks, cached)"), std::string::npos);
  const auto t1 = fs::last_write_time(levelFiles(vdb, 1)[0]);
  r = runCtvdb("histogram " + vdb + " --out " + dir.file("h"));
  EXPECT_NE(r.err.find("from the cache"), std::string::npos) << r.err;  // the analysis too
  r = runCtvdb("render " + vdb + " --size 64 48 --atlas-budget-mb 0.05 --out " + dir.file("r.png"));
  if (glUnavailable(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("levels of detail: 1..2 from the cache"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(levelFiles(vdb, 1)[0]), t1);
  // --float writes a foreign FloatGrid: nothing is cached for it.
  ASSERT_EQ(runCtvdb("convert --float " + scan + " " + dir.file("f.vdb")).exitCode, 0);
  EXPECT_TRUE(levelFiles(dir.file("f.vdb"), 1).empty());
}

// Out of core (a .vdb within a 1 MiB budget): level 1 window by window gives the levels a whole
// analysis stores (voxel for voxel in tests/sparse/lod_level_test.cpp).
TEST(LodCacheCommand, TheOutOfCoreAnalysisStoresTheSameLevels) {
  TempDir dir;
  const std::string scan = makePhantom(dir);
  ASSERT_EQ(runCtvdb("convert --no-cache " + scan + " " + dir.file("a.vdb")).exitCode, 0);
  fs::copy_file(dir.file("a.vdb"), dir.file("b.vdb"));
  RunResult r = runCtvdb("histogram " + dir.file("a.vdb") + " --out " + dir.file("a"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCtvdb("histogram " + dir.file("b.vdb") + " --memory-budget-mb 1 --out " + dir.file("b"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stored 2 levels of detail"), std::string::npos) << r.err;
  for (int l : {1, 2}) {
    ASSERT_EQ(levelFiles(dir.file("a.vdb"), l).size(), 1u);
    ASSERT_EQ(levelFiles(dir.file("b.vdb"), l).size(), 1u);
    // The files differ in the scan's path inside; their info (dims, range, leaves, tiles, memory) not.
    const RunResult ia = runCtvdb("info --json --no-cache " + levelFiles(dir.file("a.vdb"), l)[0]);
    const RunResult ib = runCtvdb("info --json --no-cache " + levelFiles(dir.file("b.vdb"), l)[0]);
    ASSERT_EQ(ia.exitCode, 0) << ia.err;
    auto strip = [](const std::string& s) {
      nlohmann::json j = nlohmann::json::parse(s);
      j.erase("path");
      return j;
    };
    EXPECT_EQ(strip(ia.out), strip(ib.out)) << l;
    EXPECT_GT(strip(ia.out)["leaves"].get<int>(), 0);
  }
}
