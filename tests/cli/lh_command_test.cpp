// `ctvdb lh`: the three outputs, the CSV layout (256 rows of 256 counts summing to the voxels),
// the report on stderr, and identical output for any thread count.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <sstream>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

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

TEST(LhCommand, WritesVdbCsvAndPng) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  const RunResult r = runCtvdb("lh " + scan + " --out " + tmp.file("lh") + " --no-cache");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("threshold"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("traced voxels"), std::string::npos) << r.err;
  EXPECT_TRUE(fileExists(tmp.file("lh.vdb")));
  const auto png = readBytes(tmp.file("lh_hist.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const auto rows = readCsv(tmp.file("lh_hist.csv"));
  ASSERT_EQ(rows.size(), 256u);
  std::uint64_t total = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 256u);
    total = std::accumulate(row.begin(), row.end(), total);
  }
  EXPECT_EQ(total, 40u * 30 * 20);
}

// Byte-identical LH outputs (.vdb, histogram CSV and PNG) for 1, 2 and 16 threads.
TEST(LhCommand, SameOutputForOneTwoAndSixteenThreadsAndOptionsApply) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  const std::string opts = " --threshold 5 --step 0.25 --max-steps 8 --no-cache";
  ASSERT_EQ(runCtvdb("--threads 1 lh " + scan + " --out " + tmp.file("a") + opts).exitCode, 0);
  for (int threads : {2, 16}) {
    const std::string b = tmp.file("b" + std::to_string(threads));
    const RunResult r = runCtvdb("--threads " + std::to_string(threads) + " lh " + scan + " --out " + b + opts);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("threshold 5,"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("max steps 8"), std::string::npos) << r.err;
    for (const char* ext : {"_hist.csv", "_hist.png", ".vdb"})
      EXPECT_TRUE(readBytes(tmp.file("a") + ext) == readBytes(b + ext)) << threads << " threads: " << ext;
  }
}

TEST(LhCommand, RejectsBadOptions) {
  TempDir tmp;
  const std::string scan = writeRampScan(tmp);
  expectBadInput(runCtvdb("lh " + scan + " --out " + tmp.file("x") + " --step 0"), "--step: ");
  expectBadInput(runCtvdb("lh " + scan + " --out " + tmp.file("x") + " --max-steps 0"), "--max-steps: ");
  EXPECT_FALSE(fileExists(tmp.file("x.vdb")));
}
