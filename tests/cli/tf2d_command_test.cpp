// ctvdb tf2d convert / lut: the exact 1D conversion through files, the LUT image, bad input.
#include <gtest/gtest.h>

#include <string>

#include "io/png_writer.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb;
using namespace ctvdb::test;

TEST(Tf2dCommand, ConvertWritesAnExactTf2d) {
  TempDir tmp;
  const io::TransferFunction1D tf1 = io::transferFunctionPreset("part");
  io::writeTransferFunction1D(tmp.file("part.tf1d"), tf1);
  const RunResult r = runCtvdb("tf2d convert " + tmp.file("part.tf1d") + " " + tmp.file("part.tf2d"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const io::TransferFunction2D tf2 = io::readTransferFunction2D(tmp.file("part.tf2d"));
  const auto lut = tf2.lookupTable();
  for (int d = 0; d < 256; ++d) {
    const auto want = tf1.evaluate((d + 0.5) / 256, 0, 1);
    for (int g = 0; g < 256; g += 51)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(lut[g * 256 + d][c], want[c], 1e-6) << d << " " << g << " " << c;
  }
}

TEST(Tf2dCommand, ValuesSpaceNeedsARange) {
  TempDir tmp;
  writeText(tmp.file("v.tf1d"), "ctvdb-tf1d 1\nspace values\npoint 100 1 0 0 0\npoint 200 1 0 0 1\n");
  RunResult r = runCtvdb("tf2d convert " + tmp.file("v.tf1d") + " " + tmp.file("v.tf2d"));
  expectBadInput(r, tmp.file("v.tf1d") + ": a 'space values' TF needs --range");
  r = runCtvdb("tf2d convert " + tmp.file("v.tf1d") + " " + tmp.file("v.tf2d") + " --range 0 400");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto lut = io::readTransferFunction2D(tmp.file("v.tf2d")).lookupTable();
  EXPECT_FLOAT_EQ(lut[10 * 256 + 50][3], 0.0f);   // value 50 * 400 / 256 + ~1 = 78: below 100
  EXPECT_FLOAT_EQ(lut[10 * 256 + 200][3], 1.0f);  // value ~313: above 200
}

TEST(Tf2dCommand, LutPngHasTheLastGradientBinOnTop) {
  TempDir tmp;
  writeText(tmp.file("a.tf2d"),
            "transfer function definition.2D :\n\n"
            "node: type: 2 0 color: 255 0 0 255\n    position: 0 0 128 128\n\nend TFD\n");
  RunResult r = runCtvdb("tf2d lut " + tmp.file("a.tf2d") + " --out " + tmp.file("a.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const io::RgbImage img = io::readPng(tmp.file("a.png"));
  ASSERT_EQ(img.width, 256);
  ASSERT_EQ(img.height, 256);
  EXPECT_EQ(img.rgb[(10 * 256 + 10) * 3 + 0], 255);   // top-left: the widget (canvas y from the top)
  EXPECT_EQ(img.rgb[(200 * 256 + 10) * 3 + 0], 0);
  EXPECT_EQ(img.rgb[(10 * 256 + 200) * 3 + 0], 0);
  r = runCtvdb("tf2d lut " + tmp.file("a.tf2d") + " --out " + tmp.file("b.png") + " --alpha");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const io::RgbImage alpha = io::readPng(tmp.file("b.png"));
  EXPECT_EQ(alpha.rgb[(10 * 256 + 10) * 3 + 1], 255);
}

TEST(Tf2dCommand, BrokenFileNamesFileAndLine) {
  TempDir tmp;
  writeText(tmp.file("bad.tf2d"), "transfer function definition.2D :\nnode: type: 2 7 color: 1 2 3 4\n");
  const RunResult r = runCtvdb("tf2d lut " + tmp.file("bad.tf2d") + " --out " + tmp.file("x.png"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(tmp.file("bad.tf2d") + ": line 2: unknown widget kind 7"), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(tmp.file("x.png")));
}
