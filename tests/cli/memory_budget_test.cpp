// --memory-budget-mb: histogram, pores and lh worked on out of core (a budget far below the
// scan), over a .vdb and straight from the reader, write the same files as with the scan in memory.
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

std::string makePhantom(const TempDir& dir) {
  const std::string mhd = dir.file("p.mhd");
  const RunResult r = runCtvdb("phantom " + mhd + " --dims 128 128 96 --seed 3");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return mhd;
}

}  // namespace

TEST(MemoryBudget, HistogramAndPoresOutOfCoreEqualInMemory) {
  TempDir tmp;
  const std::string mhd = makePhantom(tmp);
  ASSERT_EQ(runCtvdb("convert " + mhd + " " + tmp.file("p.vdb")).exitCode, 0);

  RunResult r = runCtvdb("histogram --no-cache " + mhd + " --out " + tmp.file("mem"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("out of core"), std::string::npos);
  for (const std::string& scan : {mhd, tmp.file("p.vdb")}) {
    SCOPED_TRACE(scan);
    r = runCtvdb("histogram --no-cache " + scan + " --memory-budget-mb 1 --out " + tmp.file("ooc"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
    EXPECT_EQ(readText(tmp.file("mem_1d.csv")), readText(tmp.file("ooc_1d.csv")));
    EXPECT_EQ(readText(tmp.file("mem_2d.csv")), readText(tmp.file("ooc_2d.csv")));
  }

  r = runCtvdb("pores --no-cache " + mhd + " --csv " + tmp.file("mem.csv") + " --json " + tmp.file("mem.json"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_GT(readText(tmp.file("mem.csv")).size(), 200u);  // some pores
  for (const std::string& scan : {mhd, tmp.file("p.vdb")}) {
    SCOPED_TRACE(scan);
    r = runCtvdb("pores --no-cache " + scan + " --memory-budget-mb 1 --csv " + tmp.file("ooc.csv") + " --vdb " +
                 tmp.file("ooc.vdb"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
    EXPECT_EQ(readText(tmp.file("mem.csv")), readText(tmp.file("ooc.csv")));
    EXPECT_TRUE(fileExists(tmp.file("ooc.vdb")));
  }
}

TEST(MemoryBudget, LhOutOfCoreWritesOneVdbPerChunkAndTheSameHistogram) {
  TempDir tmp;
  const std::string mhd = makePhantom(tmp);
  RunResult r = runCtvdb("lh --no-cache " + mhd + " --out " + tmp.file("mem"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCtvdb("lh --no-cache " + mhd + " --memory-budget-mb 1 --out " + tmp.file("ooc"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
  EXPECT_EQ(readText(tmp.file("mem_hist.csv")), readText(tmp.file("ooc_hist.csv")));
  EXPECT_TRUE(fileExists(tmp.file("ooc_z00000-00007.vdb")));
  EXPECT_TRUE(fileExists(tmp.file("ooc_z00088-00095.vdb")));
  EXPECT_FALSE(fileExists(tmp.file("ooc.vdb")));
}

TEST(MemoryBudget, RejectsANonPositiveBudget) {
  TempDir tmp;
  const std::string mhd = makePhantom(tmp);
  const RunResult r = runCtvdb("histogram " + mhd + " --memory-budget-mb 0 --out " + tmp.file("x"));
  EXPECT_NE(r.exitCode, 0);
}
