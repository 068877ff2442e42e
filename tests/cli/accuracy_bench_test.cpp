// `ctvdb bench accuracy`: the tables name their error measures, the step table's PSNR rises as
// the step falls (post-classified and pre-integrated), each gradient operator is closest to its
// own reference, and --plot writes the PNG and the CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

// A 32^3 uint16 sphere (radius 11, soft edge) in a low background.
std::string makeSphere(const TempDir& dir) {
  const int n = 32;
  std::vector<std::uint16_t> v(static_cast<std::size_t>(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::sqrt((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5));
        const double t = 1.0 / (1.0 + std::exp((r - 11.0) / 0.8));
        v[(static_cast<std::size_t>(z) * n + y) * n + x] = static_cast<std::uint16_t>(500 + 40000 * t);
      }
  const std::string path = dir.file("sphere_32x32x32_uint16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}

// The values of the table rows under `title` whose setting ends with `suffix` and whose error
// measure starts with `measure`.
std::vector<double> column(const std::string& out, const std::string& title, const std::string& suffix,
                           const std::string& measure) {
  std::vector<double> values;
  const auto start = out.find("### " + title + "\n");
  if (start == std::string::npos) return values;
  std::stringstream in(out.substr(start + 5 + title.size()));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) break;
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream cs(line.substr(1));
    std::string cell;
    while (std::getline(cs, cell, '|')) cells.push_back(cell.substr(1, cell.size() >= 2 ? cell.size() - 2 : 0));
    if (cells.size() < 4) continue;
    const std::string& setting = cells[0];
    if (setting.size() < suffix.size() || setting.compare(setting.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    if (cells[2].rfind(measure, 0) != 0) continue;
    values.push_back(cells[3] == "inf" ? INFINITY : std::stod(cells[3]));
  }
  return values;
}

}  // namespace

TEST(AccuracyBench, TablesMonotoneStepAndPlot) {
  TempDir tmp;
  const std::string scan = makeSphere(tmp);
  const RunResult r =
      runCtvdb("bench accuracy " + scan + " --size 48 48 --no-cache --no-gl --plot " + tmp.file("acc"));
  ASSERT_EQ(r.exitCode, 0) << r.err << r.out;
  for (const char* title : {"### Sampling step, dvr-shaded", "### Sampling step, dvr", "### Texture precision",
                            "### LH step x max steps", "### Gradient operator", "### Pre-integrated vs post-classified"})
    EXPECT_NE(r.out.find(title), std::string::npos) << title << "\n" << r.out;
  EXPECT_NE(r.out.find("| setting | time (ms, median of 3) | error measure | error |"), std::string::npos);
  EXPECT_EQ(r.out.find("not implemented"), std::string::npos) << r.out;

  for (const char* mode : {"Sampling step, dvr-shaded", "Sampling step, dvr"}) {
    const auto db = column(r.out, mode, ", CPU", "PSNR (dB, RGB) vs CPU step 0.0625");
    ASSERT_EQ(db.size(), 5u) << mode << "\n" << r.out;  // steps 4 2 1 0.5 0.25
    for (std::size_t i = 1; i < db.size(); ++i) EXPECT_GT(db[i], db[i - 1]) << mode << " row " << i << "\n" << r.out;
    const auto mad = column(r.out, mode, ", CPU", "mean abs diff (grey levels, RGB)");
    ASSERT_EQ(mad.size(), 5u) << r.out;
  }
  // 16-bit scan: the precision table compares with an 8-bit copy.
  const auto prec = column(r.out, "Texture precision", "CPU", "PSNR (dB, RGB) vs as-read CPU step 0.0625");
  ASSERT_EQ(prec.size(), 2u) << r.out;
  EXPECT_GE(prec[0], prec[1] - 1.0) << r.out;
  // LH: 3 steps x 3 max steps, error in % of the range.
  const auto lh = column(r.out, "LH step x max steps", "", "mean abs(LH - ref LH) (% of range)");
  EXPECT_EQ(lh.size(), 9u) << r.out;

  // Gradient operator: central then Sobel, each against both references.
  const std::string gradient =
      "Gradient operator (central differences, the same precomputed per voxel, 3x3x3 Sobel), dvr-shaded, step 1";
  const auto vsCentral = column(r.out, gradient, ", CPU", "PSNR (dB, RGB) vs CPU central");
  const auto vsSobel = column(r.out, gradient, ", CPU", "PSNR (dB, RGB) vs CPU sobel");
  ASSERT_EQ(vsCentral.size(), 2u) << r.out;
  ASSERT_EQ(vsSobel.size(), 2u) << r.out;
  EXPECT_GT(vsCentral[0], vsCentral[1]) << r.out;  // central is closer to the central reference
  EXPECT_GT(vsSobel[1], vsSobel[0]) << r.out;      // Sobel to the Sobel one
  // Pre-integration: steps 4 2 1 0.5, the PSNR rising as the step falls.
  for (const char* mode : {"dvr", "dvr-shaded"}) {
    const std::string title = std::string("Pre-integrated vs post-classified TF, ") + mode;
    const auto pre = column(r.out, title, "pre-integrated, CPU", "PSNR (dB, RGB) vs CPU step 0.0625");
    const auto post = column(r.out, title, "post-classified, CPU", "PSNR (dB, RGB) vs CPU step 0.0625");
    const auto postDefault = column(r.out, title, "post-classified (default), CPU", "PSNR (dB, RGB) vs CPU step 0.0625");
    ASSERT_EQ(pre.size(), 4u) << mode << "\n" << r.out;
    EXPECT_EQ(post.size() + postDefault.size(), 4u) << mode;
    for (std::size_t i = 1; i < pre.size(); ++i) EXPECT_GT(pre[i], pre[i - 1]) << mode << " row " << i;
  }

  const auto png = readBytes(tmp.file("acc_step.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const std::string csv = readText(tmp.file("acc_accuracy.csv"));
  EXPECT_NE(csv.find("knob,setting,time_ms,error_measure,error"), std::string::npos);
  EXPECT_NE(csv.find("PSNR (dB, RGB) vs CPU step 0.0625"), std::string::npos);
  EXPECT_NE(csv.find("pre-integrated"), std::string::npos);
  EXPECT_NE(csv.find("sobel"), std::string::npos);
  EXPECT_TRUE(fileExists(tmp.file("acc_step_legend.txt")));
}

TEST(AccuracyBench, JsonAndEightBitScanSkipsPrecision) {
  TempDir tmp;
  std::vector<std::uint8_t> v(16 * 16 * 16);
  for (int i = 0; i < 16 * 16 * 16; ++i) {
    const int x = i % 16, y = (i / 16) % 16, z = i / 256;
    v[i] = (x - 8) * (x - 8) + (y - 8) * (y - 8) + (z - 8) * (z - 8) < 30 ? 220 : 10;
  }
  const std::string scan = tmp.file("ball_16x16x16_uint8.raw");
  writeBytes(scan, v.data(), v.size());
  const RunResult r = runCtvdb("bench accuracy " + scan + " --size 24 24 --no-cache --no-gl --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"tables\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8-bit scan: skipped"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("### "), std::string::npos);
  EXPECT_NE(r.out.find("\"threads\""), std::string::npos) << r.out;
  EXPECT_FALSE(fileExists(scan + ".ctvdb-cache"));  // --no-cache
  expectBadInput(runCtvdb("bench accuracy " + scan + " --size 0 24 --no-cache --no-gl"), "--size: must be positive");
}
