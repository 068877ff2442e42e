// `ctvdb histogram`: the CSV layout, the cache beside the scan or in XDG_CACHE_HOME, --no-cache,
// and identical output for any thread count.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <numeric>
#include <sstream>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"
#include "tests/prerequisites.h"

using namespace ctvdb::test;

namespace {

const std::string kWalnut = std::string(CTVDB_SHARED_DATA) + "/walnut/walnut_128x96x114_uint16.raw";

std::vector<std::vector<std::uint64_t>> readCsv(const std::string& path) {
  std::vector<std::vector<std::uint64_t>> rows;
  std::stringstream in(readText(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::uint64_t> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stoull(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(HistogramCommand, Writes256RowsOf256CountsSummingToTheVoxels) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  const RunResult r = runCtvdb("histogram " + scan + " --out " + tmp.file("h"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = readCsv(tmp.file("h_2d.csv"));
  ASSERT_EQ(rows.size(), 256u);
  std::uint64_t total = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 256u);
    total = std::accumulate(row.begin(), row.end(), total);
  }
  EXPECT_EQ(total, 40u * 30 * 20);
  EXPECT_TRUE(fileExists(tmp.file("h_1d.csv")));
  EXPECT_EQ(readText(tmp.file("h_1d.csv")).substr(0, 18), "bin,low,high,count");
  const auto png = readBytes(tmp.file("h_2d.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
}

TEST(HistogramCommand, CachesBesideTheScanAndReloadsIt) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  ASSERT_EQ(runCtvdb("histogram " + scan + " --out " + tmp.file("a")).exitCode, 0);
  EXPECT_TRUE(fileExists(scan + ".ctvdb-cache"));
  const RunResult second = runCtvdb("histogram " + scan + " --out " + tmp.file("b"));
  ASSERT_EQ(second.exitCode, 0);
  EXPECT_NE(second.err.find("from the cache"), std::string::npos) << second.err;
  EXPECT_EQ(readText(tmp.file("a_2d.csv")), readText(tmp.file("b_2d.csv")));
}

TEST(HistogramCommand, CorruptOrStaleCacheIsRebuilt) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  ASSERT_EQ(runCtvdb("histogram " + scan + " --out " + tmp.file("a")).exitCode, 0);
  writeText(scan + ".ctvdb-cache", "garbage");
  const RunResult r = runCtvdb("histogram " + scan + " --out " + tmp.file("b"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("from the cache"), std::string::npos);
  EXPECT_EQ(readText(tmp.file("a_2d.csv")), readText(tmp.file("b_2d.csv")));
  // A changed scan with the old cache beside it: the key no longer matches.
  auto v = rampVolume(40, 30, 20);
  v[17] = 60000;
  writeBytes(scan, v.data(), v.size() * 2);
  const RunResult changed = runCtvdb("histogram " + scan + " --out " + tmp.file("c"));
  ASSERT_EQ(changed.exitCode, 0);
  EXPECT_EQ(changed.err.find("from the cache"), std::string::npos);
  EXPECT_NE(readText(tmp.file("a_2d.csv")), readText(tmp.file("c_2d.csv")));
}

TEST(HistogramCommand, ReadOnlyFolderCachesInXdgCacheHome) {
  TempDir tmp;
  const std::string dir = tmp.file("ro");
  std::filesystem::create_directory(dir);
  const std::string scan = writeRampScan(tmp, "ro/part_40x30x20_uint16.raw");
  ::chmod(dir.c_str(), 0555);
  const std::string cache = tmp.file("xdg");
  const RunResult r = runCtvdb("histogram " + scan + " --out " + tmp.file("h"), "XDG_CACHE_HOME=" + cache);
  ::chmod(dir.c_str(), 0755);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fileExists(scan + ".ctvdb-cache"));
  ASSERT_TRUE(fileExists(cache + "/ctvdb"));
  EXPECT_FALSE(std::filesystem::is_empty(cache + "/ctvdb"));
}

TEST(HistogramCommand, NoCacheWritesNoCache) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  const RunResult r = runCtvdb("histogram " + scan + " --no-cache --out " + tmp.file("h"), "XDG_CACHE_HOME=" + tmp.file("xdg"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fileExists(scan + ".ctvdb-cache"));
  EXPECT_FALSE(fileExists(tmp.file("xdg")));
}

// Byte-identical CSVs and PNG for 1, 2 and 16 threads, on a generated phantom and (where the
// shared data is) the walnut.
TEST(HistogramCommand, IdenticalForOneTwoAndSixteenThreads) {
  TempDir tmp;
  const std::string phantom = tmp.file("ph.mhd");
  ASSERT_EQ(runCtvdb("phantom " + phantom + " --dims 72 60 50 --seed 5").exitCode, 0);
  std::vector<std::string> scans{phantom};
  if (sharedDataPresent(kWalnut)) scans.push_back(kWalnut);
  for (const std::string& scan : scans) {
    std::string first;
    for (int threads : {1, 2, 16}) {
      const std::string prefix = tmp.file("t" + std::to_string(threads));
      const RunResult r = runCtvdb("--threads " + std::to_string(threads) + " histogram " + scan + " --no-cache --out " + prefix);
      ASSERT_EQ(r.exitCode, 0) << r.err;
      const auto png = readBytes(prefix + "_2d.png");
      const std::string all = readText(prefix + "_2d.csv") + readText(prefix + "_1d.csv") + std::string(png.begin(), png.end());
      if (first.empty()) first = all;
      EXPECT_TRUE(all == first) << scan << ", " << threads << " threads";
    }
  }
}
