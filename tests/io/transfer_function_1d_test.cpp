// The 1D transfer function: evaluation, the lookup table, the .tf1d format and the presets.
#include "io/transfer_function_1d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;
using io::TransferFunction1D;

namespace {

TransferFunction1D twoPoints() {
  TransferFunction1D tf;
  tf.points = {{0.25, {0.0, 0.2, 0.4, 0.0}}, {0.75, {1.0, 0.6, 0.4, 0.8}}};
  return tf;
}

// The problem text of the InputError that parsing `text` throws ("" when none is thrown).
std::string parseError(const std::string& text) {
  try {
    io::parseTransferFunction1D(text, "test.tf1d");
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "test.tf1d");
    return e.problem();
  }
  return "";
}

}  // namespace

TEST(TransferFunction1D, EvaluatesLinearlyAndConstantOutside) {
  const TransferFunction1D tf = twoPoints();
  auto c = tf.evaluate(0.0, 0, 1);
  EXPECT_DOUBLE_EQ(c[1], 0.2);
  EXPECT_DOUBLE_EQ(c[3], 0.0);
  c = tf.evaluate(0.5, 0, 1);
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[1], 0.4);
  EXPECT_DOUBLE_EQ(c[2], 0.4);
  EXPECT_DOUBLE_EQ(c[3], 0.4);
  c = tf.evaluate(0.625, 0, 1);
  EXPECT_DOUBLE_EQ(c[3], 0.6);
  c = tf.evaluate(1.0, 0, 1);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  EXPECT_DOUBLE_EQ(c[3], 0.8);
  EXPECT_EQ(TransferFunction1D{}.evaluate(0.5, 0, 1)[3], 0.0);
}

TEST(TransferFunction1D, ValuesSpaceMapsThroughTheScanRange) {
  TransferFunction1D tf;
  tf.space = TransferFunction1D::Space::Values;
  tf.points = {{100.0, {0, 0, 0, 0}}, {300.0, {1, 1, 1, 1}}};
  // Scan range [-100, 500]: x = 100 is t = 1/3, x = 300 is t = 2/3.
  EXPECT_NEAR(tf.evaluate(0.5, -100, 500)[3], 0.5, 1e-12);
  EXPECT_EQ(tf.evaluate(0.2, -100, 500)[3], 0.0);
  EXPECT_EQ(tf.evaluate(0.9, -100, 500)[3], 1.0);
}

TEST(TransferFunction1D, StepAtOneX) {
  TransferFunction1D tf;
  tf.points = {{0.5, {0, 0, 0, 0}}, {0.5, {1, 1, 1, 1}}};
  EXPECT_EQ(tf.evaluate(0.49, 0, 1)[3], 0.0);
  EXPECT_EQ(tf.evaluate(0.51, 0, 1)[3], 1.0);
}

TEST(TransferFunction1D, LookupTableEntriesAtTheirDensities) {
  const TransferFunction1D tf = twoPoints();
  const auto lut = tf.lookupTable(0, 1);
  ASSERT_EQ(lut.size(), 256u);
  for (int i = 0; i < 256; ++i) {
    const auto c = tf.evaluate(i / 255.0, 0, 1);
    for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(lut[i][k], static_cast<float>(c[k]));
  }
  EXPECT_EQ(tf.lookupTable(0, 1, 16).size(), 16u);
}

TEST(TransferFunction1D, FormatParseRoundTrip) {
  TransferFunction1D tf = twoPoints();
  tf.points.push_back({0.9, {0.1, 1.0 / 3.0, 0.123456789012345, 1.0}});
  tf.space = TransferFunction1D::Space::Values;
  const TransferFunction1D back = io::parseTransferFunction1D(io::formatTransferFunction1D(tf), "x");
  EXPECT_EQ(back.space, tf.space);
  ASSERT_EQ(back.points.size(), tf.points.size());
  for (std::size_t i = 0; i < tf.points.size(); ++i) {
    EXPECT_EQ(back.points[i].x, tf.points[i].x);
    EXPECT_EQ(back.points[i].rgba, tf.points[i].rgba);
  }
}

TEST(TransferFunction1D, WriteReadFile) {
  test::TempDir dir;
  const TransferFunction1D tf = io::transferFunctionPreset("part");
  io::writeTransferFunction1D(dir.file("a.tf1d"), tf);
  const TransferFunction1D back = io::readTransferFunction1D(dir.file("a.tf1d"));
  ASSERT_EQ(back.points.size(), tf.points.size());
  for (std::size_t i = 0; i < tf.points.size(); ++i) EXPECT_EQ(back.points[i].rgba, tf.points[i].rgba);
  EXPECT_THROW(io::readTransferFunction1D(dir.file("missing.tf1d")), io::InputError);
}

TEST(TransferFunction1D, ParsesCommentsBlankLinesAndSorts) {
  const TransferFunction1D tf = io::parseTransferFunction1D(
      "# a comment\n\nctvdb-tf1d 1   # header\r\nspace normalized\npoint 0.8 1 1 1 1\n  point 0.2 0 0 0 0 # low\n", "x");
  ASSERT_EQ(tf.points.size(), 2u);
  EXPECT_EQ(tf.points[0].x, 0.2);
  EXPECT_EQ(tf.points[1].x, 0.8);
  EXPECT_EQ(tf.space, TransferFunction1D::Space::Normalized);
}

TEST(TransferFunction1D, ErrorsNameTheLine) {
  EXPECT_EQ(parseError(""), "line 1: expected the header 'ctvdb-tf1d 1' (empty file)");
  EXPECT_EQ(parseError("# only\n"), "line 1: expected the header 'ctvdb-tf1d 1' (empty file)");
  EXPECT_EQ(parseError("\npoint 0 0 0 0 0\n"), "line 2: expected the header 'ctvdb-tf1d 1'");
  EXPECT_EQ(parseError("ctvdb-tf1d 2\n"), "line 1: unsupported version '2' (this reader knows version 1)");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\nspace log\n"), "line 2: unknown space 'log' (expected normalized or values)");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\nspace values\nspace values\n"), "line 3: 'space' given twice");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint 0 0 0 0 0\nspace values\n"), "line 3: 'space' must come before the points");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\n\npoint 0 0 0 0\n"), "line 3: expected 'point X R G B A' (5 numbers), got 4");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint 0 0 0 0 1.5\n"), "line 2: A = 1.5 is outside [0,1]");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint 0 -0.1 0 0 1\n"), "line 2: R = -0.1 is outside [0,1]");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint 0 0 0 abc 1\n"), "line 2: bad number for B: 'abc'");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint nan 0 0 0 1\n"), "line 2: X is not finite: 'nan'");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\npoint 0 0 inf 0 1\n"), "line 2: G is not finite: 'inf'");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\nspace values\n"), "line 2: no control points (at least one 'point X R G B A' is needed)");
  EXPECT_EQ(parseError("ctvdb-tf1d 1\ncolour 1\n"), "line 2: unknown keyword 'colour' (expected space or point)");
  // The file name leads what().
  try {
    io::parseTransferFunction1D("nope", "my.tf1d");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "my.tf1d: line 1: expected the header 'ctvdb-tf1d 1'");
  }
}

TEST(TransferFunction1D, PresetsAreValid) {
  const auto names = io::transferFunctionPresetNames();
  ASSERT_EQ(names.size(), 4u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const TransferFunction1D tf = io::transferFunctionPreset(name);
    ASSERT_FALSE(tf.points.empty());
    for (std::size_t i = 0; i < tf.points.size(); ++i) {
      if (i) { EXPECT_LE(tf.points[i - 1].x, tf.points[i].x); }
      for (double c : tf.points[i].rgba) EXPECT_TRUE(c >= 0 && c <= 1);
    }
    // Survives its own file format.
    const TransferFunction1D back = io::parseTransferFunction1D(io::formatTransferFunction1D(tf), name);
    EXPECT_EQ(back.points.size(), tf.points.size());
  }
  const auto alpha = [](const std::string& n, double t) { return io::transferFunctionPreset(n).evaluate(t, 0, 1)[3]; };
  EXPECT_EQ(alpha("part", 0.0), 0.0);
  EXPECT_EQ(alpha("part", 0.3), 0.0);
  EXPECT_EQ(alpha("part", 0.6), 1.0);
  EXPECT_GT(alpha("part-translucent", 0.6), 0.0);
  EXPECT_LT(alpha("part-translucent", 1.0), 0.2);
  EXPECT_EQ(alpha("dense", 0.7), 0.0);
  EXPECT_EQ(alpha("dense", 0.95), 1.0);
  EXPECT_EQ(alpha("pores", 0.05), 1.0);
  EXPECT_LT(alpha("pores", 0.7), 0.05);
  EXPECT_GT(io::transferFunctionPreset("pores").evaluate(0.05, 0, 1)[0], 0.8);  // red
  EXPECT_THROW(io::transferFunctionPreset("nope"), std::invalid_argument);
}
