// --memory-budget-mb: histogram, pores and lh worked on out of core (a budget far below the
// scan), over a .vdb and straight from the reader, write the same files as with the scan in memory.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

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
    // Read back from jemalloc's settings, not echoed: each window's pages leave within a second,
    // and between windows at once where the process nears the budget (always, at 1 MB).
    EXPECT_NE(r.err.find("freed memory goes back to the system within 1000 ms, and at once between windows near "
                         "the budget"),
              std::string::npos)
        << r.err;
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
  expectBadInput(r, "--memory-budget-mb: ");
}

TEST(MemoryBudget, QuantizeAndClampFloatScansOutOfCoreEqualInMemory) {
  TempDir tmp;
  // A float scan, 64x60x144, with NaN and Inf voxels, named so that its dims and type are known
  // (tall enough that 1 MB holds some of its block layers, quantized or not, not all).
  const int nx = 64, ny = 60, nz = 144;
  std::vector<float> v(static_cast<std::size_t>(nx) * ny * nz);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        v[(static_cast<std::size_t>(z) * ny + y) * nx + x] = std::sin(0.17f * x + 0.05f * z) * std::cos(0.11f * y) * 2.5f;
  v[(static_cast<std::size_t>(20) * ny + 7) * nx + 9] = std::numeric_limits<float>::quiet_NaN();
  v[(static_cast<std::size_t>(60) * ny + 2) * nx + 63] = std::numeric_limits<float>::infinity();
  v[(static_cast<std::size_t>(70) * ny + 59) * nx + 1] = -std::numeric_limits<float>::infinity();
  const std::string raw = tmp.file("f_64x60x144_float32.raw");
  writeBytes(raw, v.data(), v.size() * sizeof(float));

  for (const std::string& options : {std::string("--quantize --nonfinite clamp"), std::string("--nonfinite clamp"),
                                     std::string("--quantize --nonfinite zero")}) {
    SCOPED_TRACE(options);
    RunResult r = runCtvdb("histogram --no-cache " + raw + " " + options + " --out " + tmp.file("mem"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find("out of core"), std::string::npos);
    r = runCtvdb("histogram --no-cache " + raw + " " + options + " --memory-budget-mb 1 --out " + tmp.file("ooc"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
    if (options.find("clamp") != std::string::npos) {
      // The repair is reported once, with the whole scan's count, by the first pass.
      const std::size_t at = r.err.find("warning: ");
      ASSERT_NE(at, std::string::npos) << r.err;
      EXPECT_EQ(r.err.find("warning: ", at + 1), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("3 voxels are NaN or Inf; the first is at (9, 7, 20)"), std::string::npos) << r.err;
    }
    EXPECT_EQ(readText(tmp.file("mem_1d.csv")), readText(tmp.file("ooc_1d.csv")));
    EXPECT_EQ(readText(tmp.file("mem_2d.csv")), readText(tmp.file("ooc_2d.csv")));
  }
  // Refused out of core as in memory: exit 2, the whole scan's count.
  const RunResult refused = runCtvdb("histogram --no-cache " + raw + " --quantize --memory-budget-mb 1 --out " + tmp.file("x"));
  EXPECT_EQ(refused.exitCode, 2);
  EXPECT_NE(refused.err.find("3 voxels are NaN or Inf"), std::string::npos) << refused.err;
}
