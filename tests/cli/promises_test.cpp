// What README promises and the code must keep (issue 14): render checks every option before the
// scan is read; an option that cannot apply is an error; an empty render warns and exits 0; the
// phantom and the benchmarks follow --threads and say so; `info` counts a delay-loaded .vdb's
// leaves as loaded; a foreign FloatGrid's analysis cache is keyed by its voxels; lh plans its
// chunks with the halo its traces read.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

// A 16^3 uint8 scan whose voxels are all non-zero (so a --float .vdb of it has every voxel active).
std::string makeDenseScan(const TempDir& dir, const std::string& name, int add) {
  std::vector<unsigned char> v(16 * 16 * 16);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<unsigned char>(1 + (i * 7 + add) % 200);
  const std::string path = dir.file(name + "_16x16x16_uint8.raw");
  writeBytes(path, v.data(), v.size());
  return path;
}

}  // namespace

// Every option is checked before the scan is read: the scan here does not exist, and each error
// names the option or the file that is wrong, never the scan.
TEST(Promises, RenderChecksItsOptionsBeforeReadingTheScan) {
  TempDir dir;
  const std::string missing = dir.file("nowhere_8x8x8_uint8.raw");
  const std::string out = " --out " + dir.file("x.png");
  writeText(dir.file("broken.tf1d"), "ctvdb-tf1d 1\nspace normalized\npoint 0.5 1 1\n");
  struct Case {
    std::string args, error;
  };
  const Case cases[] = {
      {"--preset nosuch", "--preset: unknown transfer function preset 'nosuch'"},
      {"--size 0 5", "--size: must be positive"},
      {"--tf " + dir.file("broken.tf1d"), dir.file("broken.tf1d") + ": line 3"},
      {"--mode gm2d --tf2d " + dir.file("none.tf2d"), dir.file("none.tf2d") + ": cannot open"},
  };
  for (const Case& c : cases) {
    const RunResult r = runCtvdb("render " + missing + " " + c.args + out);
    expectBadInput(r, c.error);
    EXPECT_EQ(r.err.find(missing), std::string::npos) << c.args << ": the scan was read first: " << r.err;
  }
  EXPECT_FALSE(fileExists(dir.file("x.png")));
}

TEST(Promises, AnOptionThatCannotApplyIsAnError) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const std::string out = " --out " + dir.file("x.png");
  writeText(dir.file("a.tf1d"), "ctvdb-tf1d 1\nspace normalized\npoint 0 1 1 1 0\npoint 1 1 1 1 1\n");
  writeText(dir.file("a.tf2d"), "transfer function definition.2D :\nnode: type: 2 0 color: 255 255 255 255\n"
                                "    position: 0 0 256 256\nend TFD\n");
  const std::string lh = "render " + scan + " --reference --mode lh --tf2d " + dir.file("a.tf2d");
  expectBadInput(runCtvdb(lh + " --tf " + dir.file("a.tf1d") + out), "--tf: not used by --mode lh");
  expectBadInput(runCtvdb(lh + " --preset dense" + out), "--preset: not used by --mode lh");
  const std::string gm2d = "render " + scan + " --reference --mode gm2d --tf2d " + dir.file("a.tf2d");
  expectBadInput(runCtvdb(gm2d + " --preset dense" + out), "--preset: not used by --mode gm2d with --tf2d");
  expectBadInput(runCtvdb("render " + scan + " --reference --clip-layer 2" + out), "--clip-layer requires --clip");
  expectBadInput(runCtvdb("render " + scan + " --reference --tf " + dir.file("a.tf1d") + " --preset dense" + out),
                 "--tf excludes --preset");
  EXPECT_FALSE(fileExists(dir.file("x.png")));
  // The same with what they apply to: fine.
  const RunResult ok = runCtvdb("render " + scan + " --reference --clip 0 0 0 20 20 10 --clip-layer 2 --tf " +
                                dir.file("a.tf1d") + " --size 16 16" + out);
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

TEST(Promises, AnEmptyRenderWarnsWhyAndExitsZero) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  writeText(dir.file("clear.tf1d"), "ctvdb-tf1d 1\nspace normalized\npoint 0 1 1 1 0\npoint 1 1 1 1 0\n");
  const std::string common = "render " + scan + " --reference --size 24 24 --out " + dir.file("e.png");
  RunResult r = runCtvdb(common + " --clip 100 100 100 120 120 120");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fileExists(dir.file("e.png")));
  EXPECT_NE(r.err.find("warning: " + dir.file("e.png") + " is empty"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the clip box lies outside the scan"), std::string::npos) << r.err;
  r = runCtvdb(common + " --mode dvr --tf " + dir.file("clear.tf1d"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("the transfer function makes no block visible"), std::string::npos) << r.err;
  r = runCtvdb(common + " --mode dvr");  // the default preset shows the part
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(Promises, ThePhantomAndTheBenchmarksFollowThreads) {
  TempDir dir;
  RunResult r = runCtvdb("--threads 1 phantom " + dir.file("p.mhd") + " --dims 24 24 24");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("; 1 threads)"), std::string::npos) << r.err;
  const std::string scan = writeRampScan(dir);
  for (const char* bench : {"ingest", "histogram"}) {
    r = runCtvdb("--threads 1 bench " + std::string(bench) + " " + scan + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["threads"], 1) << bench;
  }
}

TEST(Promises, InfoCountsTheLeavesOfADelayLoadedVdbAsLoaded) {
  TempDir dir;
  const std::string scan = writeRampScan(dir), vdb = dir.file("s.vdb");
  ASSERT_EQ(runCtvdb("convert --no-cache " + scan + " " + vdb).exitCode, 0);
  const RunResult a = runCtvdb("info --json --no-cache " + scan), b = runCtvdb("info --json --no-cache " + vdb);
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const double inMemory = nlohmann::json::parse(a.out)["memory_bytes"].get<double>();
  const double delayLoaded = nlohmann::json::parse(b.out)["memory_bytes"].get<double>();
  EXPECT_NEAR(delayLoaded / inMemory, 1.0, 0.02) << inMemory << " in memory, " << delayLoaded << " from the .vdb";
}

// A standard FloatGrid (convert --float) is keyed by its voxels: a file rewritten in place with
// other voxels (same path, same active voxel count) does not find the first one's analysis.
TEST(Promises, AForeignFloatGridsCacheIsKeyedByItsVoxels) {
  TempDir dir;
  const std::string vdb = dir.file("f.vdb");
  auto histogramOf = [&](const std::string& prefix) {
    const RunResult r = runCtvdb("histogram " + vdb + " --out " + dir.file(prefix));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r;
  };
  ASSERT_EQ(runCtvdb("convert --no-cache --float " + makeDenseScan(dir, "a", 0) + " " + vdb).exitCode, 0);
  EXPECT_EQ(histogramOf("a1").err.find("from the cache"), std::string::npos);
  EXPECT_NE(histogramOf("a2").err.find("from the cache"), std::string::npos);
  ASSERT_EQ(runCtvdb("convert --no-cache --float " + makeDenseScan(dir, "b", 1) + " " + vdb).exitCode, 0);
  const RunResult b = histogramOf("b");
  EXPECT_EQ(b.err.find("from the cache"), std::string::npos) << b.err;
  ASSERT_EQ(runCtvdb("histogram --no-cache " + vdb + " --out " + dir.file("fresh")).exitCode, 0);
  EXPECT_EQ(readText(dir.file("b_2d.csv")), readText(dir.file("fresh_2d.csv")));
  EXPECT_NE(readText(dir.file("a1_2d.csv")), readText(dir.file("b_2d.csv")));
}

// lh reads ceil((max-steps x step + 2) / 8) block layers of halo: its chunks are planned with
// them, so its windows stay within the budget (with the gradient's one layer they would not).
TEST(Promises, LhPlansItsChunksWithTheHaloItReads) {
  TempDir dir;
  const std::string mhd = dir.file("p.mhd");
  ASSERT_EQ(runCtvdb("phantom " + mhd + " --dims 128 128 256 --seed 3").exitCode, 0);
  const int budgetMb = 8;
  const RunResult r = runCtvdb("lh --no-cache " + mhd + " --memory-budget-mb " + std::to_string(budgetMb) +
                               " --step 2 --max-steps 25 --out " + dir.file("lh"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("and 7 of halo"), std::string::npos) << r.err;  // ceil((25 x 2 + 2) / 8)
  const auto at = r.err.find("about ");
  ASSERT_NE(at, std::string::npos) << r.err;
  double windowMb = 0;
  ASSERT_EQ(std::sscanf(r.err.c_str() + at, "about %lf MB a window", &windowMb), 1) << r.err;
  EXPECT_LE(windowMb, budgetMb) << r.err;
}
