// `ctvdb bench pores-accuracy`: on simulated CT reconstructions it prints, per noise level, the
// recall/precision table with the median volume error, the CNR of a 1.5-voxel pore, the false
// pores predicted against those counted, the POD's a90 and a90/95, and the threshold
// reproducibility; --plot writes the POD PNG, its legend and the CSV of hits and misses; an
// unknown preset is bad input; a reconstruction noisier than the presets (--views, --photons)
// keeps its precision.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

TEST(PoreAccuracyBench, CtLevelsTablesPodAndReproducibility) {
  TempDir tmp;
  const std::string prefix = tmp.file("acc");
  const RunResult r = runCtvdb("bench pores-accuracy --dims 48 48 48 --seeds 1 --ct-preset low high --plot " + prefix);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* text : {"### CT reconstruction, preset low", "### CT reconstruction, preset high",
                           "CNR of a 1.5-voxel pore:", "| >= 1.5 (all) |", "median volume error",
                           "| predicted (sum over seeds) |", "| counted against the truth |", "a90 = ", "a90/95 = ",
                           "| -5 % of the gap |", "| +5 % of the gap |"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  const auto png = readBytes(prefix + "_pod.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_NE(readText(prefix + "_pod_legend.txt").find("probability of detection"), std::string::npos);
  std::istringstream csv(readText(prefix + "_pod.csv"));
  std::string line;
  int rows = 0, levels = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("# CT reconstruction", 0) == 0) ++levels;
    else if (!line.empty() && line != "size,hit,pod") {
      ++rows;
      const double pod = std::stod(line.substr(line.rfind(',') + 1));
      EXPECT_GE(pod, 0.0);
      EXPECT_LE(pod, 1.0);
    }
  }
  EXPECT_EQ(levels, 2);
  EXPECT_GT(rows, 10);  // every truth pore of both scans, a hit or a miss
}

TEST(PoreAccuracyBench, UnknownPresetIsBadInput) {
  const RunResult r = runCtvdb("bench pores-accuracy --dims 32 32 32 --seeds 1 --ct-preset loud");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("error: --ct-preset: unknown preset \"loud\""), std::string::npos) << r.err;
}

TEST(PoreAccuracyBench, AReconstructionNoisierThanThePresetsKeepsItsPrecision) {
  // A third of the high preset's views: its noise (sigma about 5600 against a gap of 13000) is
  // so strong that air and aluminium leave only a shallow valley in the histogram. Read as one
  // population, the air would be its low tail clamped at 0 and the material the air, and nearly
  // every pore reported would be noise (precision 0.07 on this seed before).
  const RunResult r = runCtvdb("bench pores-accuracy --seeds 1 --ct-preset high --views 120");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_NE(r.out.find("### CT reconstruction, preset high, 120 views"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(chosen by their means: the noise crosses the ISO levels)"), std::string::npos) << r.out;
  const std::size_t row = r.out.find("| >= 1.5 (all) |");
  ASSERT_NE(row, std::string::npos) << r.out;
  std::istringstream cells(r.out.substr(row, r.out.find('\n', row) - row));
  std::string cell;
  std::vector<std::string> parts;
  while (std::getline(cells, cell, '|')) parts.push_back(cell);
  ASSERT_GE(parts.size(), 6u) << r.out;  // "", label, true, found, recall, precision, ...
  const double recall = std::stod(parts[4]), precision = std::stod(parts[5]);
  EXPECT_GE(precision, 0.9) << r.out;
  EXPECT_GE(recall, 0.7) << r.out;
}
