// Float scans with NaN and Inf (issue 8): `--nonfinite refuse` (the default, see also
// bad_input_test.cpp) names how many and where the first is, for raw, MetaImage and with
// --quantize; `zero` and `clamp` repair, report the count, and nothing non-finite reaches the
// value range, the histograms, pores or a render.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

constexpr int NX = 10, NY = 9, NZ = 8;

// A float ramp 100 + 0.5 i (so 0 is outside its range) with a NaN at (3, 2, 1), +Inf at (0, 0, 5)
// and -Inf at (9, 8, 7).
std::string makeScan(const TempDir& dir, const std::string& name = "f_10x9x8_float32.raw") {
  std::vector<float> v(NX * NY * NZ);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 100.0f + 0.5f * static_cast<float>(i % 97);
  v[(1 * NY + 2) * NX + 3] = std::numeric_limits<float>::quiet_NaN();
  v[(5 * NY + 0) * NX + 0] = std::numeric_limits<float>::infinity();
  v[(7 * NY + 8) * NX + 9] = -std::numeric_limits<float>::infinity();
  const std::string path = dir.file(name);
  writeBytes(path, v.data(), v.size() * 4);
  return path;
}

TEST(NonFinite, RefusedByDefaultWithCountAndFirstPlace) {
  TempDir tmp;
  const std::string raw = makeScan(tmp);
  for (const std::string extra : {"", " --nonfinite refuse", " --quantize"}) {
    const RunResult r = runCtvdb("info " + raw + extra);
    EXPECT_EQ(r.exitCode, 2) << extra;
    EXPECT_NE(r.err.find("error: " + raw + ": 3 voxels are NaN or Inf; the first is at (3, 2, 1)"), std::string::npos)
        << extra << ": " << r.err;
    EXPECT_NE(r.err.find("--nonfinite zero|clamp"), std::string::npos) << r.err;
  }
  // Through a MetaImage header, the message names the header's scan.
  writeText(tmp.file("f.mhd"), "NDims = 3\nDimSize = 10 9 8\nElementType = MET_FLOAT\nElementDataFile = f_10x9x8_float32.raw\n");
  const RunResult m = runCtvdb("histogram " + tmp.file("f.mhd") + " --out " + tmp.file("h"));
  EXPECT_EQ(m.exitCode, 2);
  EXPECT_NE(m.err.find("3 voxels are NaN or Inf; the first is at (3, 2, 1)"), std::string::npos) << m.err;
  EXPECT_FALSE(fileExists(tmp.file("h_1d.csv")));
  EXPECT_NE(runCtvdb("info " + raw + " --nonfinite ignore").exitCode, 0);
}

TEST(NonFinite, ZeroAndClampRepairAndReport) {
  TempDir tmp;
  const std::string raw = makeScan(tmp);
  struct Case {
    std::string option;
    double min, max;
  };
  // zero: the three voxels become 0 (below the ramp); clamp: the ramp's own range.
  for (const Case& c : {Case{"zero", 0.0, 148.0}, Case{"clamp", 100.0, 148.0}}) {
    for (const std::string quantize : {"", " --quantize"}) {
      const RunResult r = runCtvdb("info " + raw + " --json --nonfinite " + c.option + quantize);
      ASSERT_EQ(r.exitCode, 0) << c.option << quantize << ": " << r.err;
      EXPECT_NE(r.err.find("warning: " + raw + ": 3 voxels are NaN or Inf; the first is at (3, 2, 1); repaired"),
                std::string::npos)
          << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_DOUBLE_EQ(j["min"].get<double>(), c.min) << c.option << quantize;
      EXPECT_DOUBLE_EQ(j["max"].get<double>(), c.max) << c.option << quantize;
    }
  }
  // A scan without NaN or Inf is read silently whatever the option.
  std::vector<float> clean(8 * 8 * 8, 2.5f);
  writeBytes(tmp.file("c_8x8x8_float32.raw"), clean.data(), clean.size() * 4);
  const RunResult r = runCtvdb("info " + tmp.file("c_8x8x8_float32.raw") + " --nonfinite clamp");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(NonFinite, RepairedValuesNeverPropagate) {
  TempDir tmp;
  const std::string raw = makeScan(tmp);
  for (const std::string option : {"zero", "clamp"}) {
    const std::string prefix = tmp.file("h_" + option);
    const RunResult h = runCtvdb("histogram " + raw + " --no-cache --nonfinite " + option + " --out " + prefix);
    ASSERT_EQ(h.exitCode, 0) << h.err;
    for (const std::string f : {"_1d.csv", "_2d.csv"}) {
      const std::string text = readText(prefix + f);
      EXPECT_EQ(text.find("nan"), std::string::npos) << f;
      EXPECT_EQ(text.find("inf"), std::string::npos) << f;
    }
    EXPECT_NE(h.err.find("values "), std::string::npos);
    EXPECT_EQ(h.err.find("nan"), std::string::npos) << h.err;
    EXPECT_EQ(h.err.find("inf"), std::string::npos) << h.err;
    const std::string json = tmp.file("p_" + option + ".json");
    const RunResult p = runCtvdb("pores " + raw + " --no-cache --nonfinite " + option + " --json " + json);
    ASSERT_EQ(p.exitCode, 0) << p.err;
    const std::string text = readText(json);
    EXPECT_EQ(text.find("nan"), std::string::npos);
    EXPECT_EQ(text.find("null"), std::string::npos) << "a NaN became JSON null";
    EXPECT_FALSE(nlohmann::json::parse(text).is_discarded());  // valid JSON (parse throws otherwise)
    const RunResult img = runCtvdb("render " + raw + " --reference --nonfinite " + option + " --size 24 24 --out " +
                                   tmp.file("r_" + option + ".png"));
    EXPECT_EQ(img.exitCode, 0) << img.err;
  }
}

}  // namespace
