// `ctvdb render`: the CPU reference and the GL raycaster write the same picture (PSNR), the
// composed shader is dumped with only the units the mode uses, bad modes are refused. The GL
// parts skip where no OpenGL 4.5 context can be made.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/png_writer.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "tests/cli/cli_support.h"
#include "tests/test_support.h"
#include "tests/prerequisites.h"

using namespace ctvdb::test;

namespace {

double psnrRgb(const ctvdb::io::RgbImage& a, const ctvdb::io::RgbImage& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) se += (double(a.rgb[i]) - b.rgb[i]) * (double(a.rgb[i]) - b.rgb[i]);
  if (se == 0) return INFINITY;
  return 10.0 * std::log10(255.0 * 255.0 / (se / a.rgb.size()));
}

TEST(RenderCommand, GlMatchesTheReference) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  for (const char* mode : {"iso", "dvr-shaded"}) {
    const std::string common = scan + " --mode " + mode + " --size 48 40 --camera 30 20 1.8";
    const RunResult ref = runCtvdb("render " + common + " --reference --out " + dir.file("ref.png"));
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    const RunResult gl = runCtvdb("render " + common + " --out " + dir.file("gl.png"));
    if (!glPresent(!glMissingIn(gl.exitCode, gl.err), gl.err)) GTEST_SKIP() << gl.err;
    ASSERT_EQ(gl.exitCode, 0) << gl.err;
    const auto a = ctvdb::io::readPng(dir.file("ref.png")), b = ctvdb::io::readPng(dir.file("gl.png"));
    ASSERT_EQ(a.width, 48);
    ASSERT_EQ(a.height, 40);
    ASSERT_EQ(b.width, 48);
    EXPECT_GE(psnrRgb(a, b), 40.0) << mode;
  }
}

TEST(RenderCommand, DumpsTheComposedShader) {
  TempDir dir;
  const RunResult r = runCtvdb("render " + writeRampScan(dir) + " --mode dvr --dump-shader");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("#version 450 core", 0), 0u);
  EXPECT_NE(r.out.find("unit: classify_1d.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: jitter.glsl"), std::string::npos);
}

TEST(RenderCommand, RefusesUnknownModesAndMissingOutput) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  expectBadInput(runCtvdb("render " + scan + " --mode mip --out " + dir.file("x.png")), "--mode: ");
  expectBadInput(runCtvdb("render " + scan + " --mode dvr"), "--out is required");
  expectBadInput(runCtvdb("render " + scan + " --mode dvr --shaded --out " + dir.file("x.png")), "--shaded: only with");
}

int maxDiffRgb(const ctvdb::io::RgbImage& a, const ctvdb::io::RgbImage& b) {
  int m = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) m = std::max(m, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
  return m;
}

// gm2d: the 2D TF of --tf2d, reference and GL alike, shaded with --shaded.
TEST(RenderCommand, Gm2dGlMatchesTheReference) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  ctvdb::io::TransferFunction2D tf;
  tf.widgets = {ctvdb::io::Widget::make(ctvdb::io::WidgetKind::Gauss, 60, 0, 196, 256, {0.9, 0.6, 0.3, 0.2}),
                ctvdb::io::Widget::make(ctvdb::io::WidgetKind::Solid, 150, 0, 106, 200, {0.3, 0.6, 0.9, 0.05})};
  ctvdb::io::writeTransferFunction2D(dir.file("a.tf2d"), tf);
  for (const char* mode : {"gm2d", "gm2d --shaded", "gm2d-shaded"}) {
    const std::string common =
        scan + " --mode " + mode + " --tf2d " + dir.file("a.tf2d") + " --size 48 40 --camera 30 20 1.8";
    const RunResult ref = runCtvdb("render " + common + " --reference --out " + dir.file("ref.png"));
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    EXPECT_NE(ref.err.find(std::string(std::string(mode) == "gm2d" ? "gm2d," : "gm2d-shaded,")), std::string::npos) << ref.err;
    const RunResult gl = runCtvdb("render " + common + " --out " + dir.file("gl.png"));
    if (!glPresent(!glMissingIn(gl.exitCode, gl.err), gl.err)) GTEST_SKIP() << gl.err;
    ASSERT_EQ(gl.exitCode, 0) << gl.err;
    const auto a = ctvdb::io::readPng(dir.file("ref.png")), b = ctvdb::io::readPng(dir.file("gl.png"));
    ASSERT_EQ(a.width, 48);
    ASSERT_EQ(b.width, 48);
    int lit = 0;
    for (auto c : a.rgb) lit += c != 0;
    EXPECT_GT(lit, 48 * 40 / 4) << mode;
    EXPECT_GE(psnrRgb(a, b), 40.0) << mode;
  }
}

// A .tf1d given to --tf2d is converted exactly: gm2d draws what dvr draws with it (--tf).
TEST(RenderCommand, Gm2dOfATf1dMatchesDvr) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  ctvdb::io::writeTransferFunction1D(dir.file("a.tf1d"), ctvdb::io::transferFunctionPreset("part-translucent"));
  const std::string common = scan + " --size 48 40 --camera 30 20 1.8 --reference";
  for (auto [dvr, gm2d] : {std::pair{"dvr", "gm2d"}, std::pair{"dvr-shaded", "gm2d --shaded"}}) {
    const RunResult a = runCtvdb("render " + common + " --mode " + dvr + " --tf " + dir.file("a.tf1d") + " --out " + dir.file("dvr.png"));
    ASSERT_EQ(a.exitCode, 0) << a.err;
    const RunResult b = runCtvdb("render " + common + " --mode " + gm2d + " --tf2d " + dir.file("a.tf1d") + " --out " + dir.file("gm2d.png"));
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_LE(maxDiffRgb(ctvdb::io::readPng(dir.file("dvr.png")), ctvdb::io::readPng(dir.file("gm2d.png"))), 1) << gm2d;
  }
}

TEST(RenderCommand, Gm2dBrokenTf2dNamesFileAndLine) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  writeText(dir.file("bad.tf2d"), "transfer function definition.2D :\nnode: type: 2 7 color: 1 2 3 4\n");
  for (const char* engine : {" --reference", ""}) {
    const RunResult r =
        runCtvdb("render " + scan + " --mode gm2d --tf2d " + dir.file("bad.tf2d") + engine + " --out " + dir.file("x.png"));
    expectBadInput(r, dir.file("bad.tf2d") + ": line 2: unknown widget kind 7");
    EXPECT_FALSE(fileExists(dir.file("x.png")));
  }
  // --tf2d belongs to gm2d.
  expectBadInput(runCtvdb("render " + scan + " --mode dvr --tf2d " + dir.file("bad.tf2d") + " --out " + dir.file("x.png")),
                 "--tf2d: only with");
}

TEST(RenderCommand, DumpsTheGm2dShader) {
  TempDir dir;
  const RunResult r = runCtvdb("render " + writeRampScan(dir) + " --mode gm2d --dump-shader");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("unit: classify_2d_gm.glsl"), std::string::npos);
  EXPECT_NE(r.out.find("unit: gradient.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: classify_1d.glsl"), std::string::npos);
  const RunResult s = runCtvdb("render " + writeRampScan(dir) + " --mode gm2d --shaded --dump-shader");
  ASSERT_EQ(s.exitCode, 0) << s.err;
  EXPECT_NE(s.out.find("unit: shade_phong.glsl"), std::string::npos);
}

// lh and fs: the LH volume / the feature size computed on the fly (their settings printed), the 2D TF
// of --tf2d (required), reference and GL alike; fs takes the 1D TF of --preset for the rest.
TEST(RenderCommand, LhAndFsGlMatchTheReference) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  ctvdb::io::TransferFunction2D tf;
  tf.widgets = {ctvdb::io::Widget::make(ctvdb::io::WidgetKind::Gauss, 0, 0, 256, 256, {0.9, 0.6, 0.3, 0.3})};
  ctvdb::io::writeTransferFunction2D(dir.file("a.tf2d"), tf);
  for (const char* mode : {"lh", "lh --shaded", "fs", "fs-shaded"}) {
    const bool lh = std::string(mode).rfind("lh", 0) == 0;
    // lh classifies by --tf2d alone: a --preset there is an error (issue 14).
    const std::string common = scan + " --mode " + mode + " --tf2d " + dir.file("a.tf2d") +
                               (lh ? "" : " --preset part-translucent") + " --size 48 40 --camera 30 20 1.8";
    const RunResult ref = runCtvdb("render " + common + " --reference --out " + dir.file("ref.png"));
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    EXPECT_NE(ref.err.find(lh ? "lh: homogeneity threshold" : "fs: pore threshold"), std::string::npos) << ref.err;
    const RunResult gl = runCtvdb("render " + common + " --out " + dir.file("gl.png"));
    if (!glPresent(!glMissingIn(gl.exitCode, gl.err), gl.err)) GTEST_SKIP() << gl.err;
    ASSERT_EQ(gl.exitCode, 0) << gl.err;
    const auto a = ctvdb::io::readPng(dir.file("ref.png")), b = ctvdb::io::readPng(dir.file("gl.png"));
    ASSERT_EQ(a.width, 48);
    ASSERT_EQ(b.width, 48);
    int lit = 0;
    for (auto c : a.rgb) lit += c != 0;
    EXPECT_GT(lit, 48 * 40 / 8) << mode;
    EXPECT_GE(psnrRgb(a, b), 40.0) << mode;
  }
  // lh and fs need --tf2d.
  expectBadInput(runCtvdb("render " + scan + " --mode lh --reference --out " + dir.file("x.png")), "--tf2d (with --mode lh / fs) is required");
  expectBadInput(runCtvdb("render " + scan + " --mode fs --reference --out " + dir.file("x.png")), "--tf2d (with --mode lh / fs) is required");
  const RunResult d = runCtvdb("render " + scan + " --mode fs --dump-shader");
  ASSERT_EQ(d.exitCode, 0) << d.err;
  EXPECT_NE(d.out.find("unit: classify_fs.glsl"), std::string::npos);
  EXPECT_EQ(d.out.find("unit: shade_phong.glsl"), std::string::npos);
}

}  // namespace

// --gradient, --preintegrated and --atlas-budget-mb: the GL picture matches the reference with the
// same knobs, the budget line names the levels shown, and bad combinations are refused.
TEST(RenderCommand, GradientPreintegrationAndAtlasBudget) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const std::string common = scan + " --size 48 40 --camera 30 20 1.8";
  for (const std::string knobs : {"--mode dvr-shaded --gradient sobel", "--mode dvr-shaded --gradient precomputed",
                                   "--mode dvr --preintegrated --step 2"}) {
    const RunResult ref = runCtvdb("render " + common + " " + knobs + " --reference --out " + dir.file("ref.png"));
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    const RunResult gl = runCtvdb("render " + common + " " + knobs + " --out " + dir.file("gl.png"));
    if (!glPresent(!glMissingIn(gl.exitCode, gl.err), gl.err)) GTEST_SKIP() << gl.err;
    ASSERT_EQ(gl.exitCode, 0) << gl.err;
    EXPECT_GE(psnrRgb(ctvdb::io::readPng(dir.file("ref.png")), ctvdb::io::readPng(dir.file("gl.png"))), 40.0) << knobs;
  }
  const RunResult d = runCtvdb("render " + scan + " --mode dvr-shaded --gradient sobel --dump-shader");
  EXPECT_NE(d.out.find("unit: gradient_sobel.glsl"), std::string::npos);
  const RunResult t = runCtvdb("render " + scan + " --mode dvr-shaded --gradient precomputed --dump-shader");
  EXPECT_NE(t.out.find("unit: gradient_texture.glsl"), std::string::npos);
  EXPECT_EQ(t.out.find("unit: gradient.glsl"), std::string::npos);
  // A budget of one brick slot: the whole scan at a coarser level.
  const RunResult small = runCtvdb("render " + common + " --mode dvr-shaded --atlas-budget-mb 0.01 --out " + dir.file("b.png"));
  ASSERT_EQ(small.exitCode, 0) << small.err;
  EXPECT_NE(small.err.find("atlas budget: 0.0 MB (--atlas-budget-mb"), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("at level 1"), std::string::npos) << small.err;
  EXPECT_EQ(small.err.find("at level 0"), std::string::npos) << small.err;
  expectBadInput(runCtvdb("render " + scan + " --mode iso --preintegrated --out " + dir.file("x.png")), "--preintegrated: only with");
  expectBadInput(runCtvdb("render " + scan + " --gradient prewitt --out " + dir.file("x.png")), "--gradient: ");
  expectBadInput(runCtvdb("render " + scan + " --atlas-budget-mb 0 --out " + dir.file("x.png")), "--atlas-budget-mb: ");
}

// Byte-identical PNGs for 1, 2 and 16 threads: the GL raycaster on llvmpipe (every mode family,
// with jitter and a clip box) and the CPU reference.
TEST(RenderCommand, IdenticalForOneTwoAndSixteenThreads) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const std::string tf2d = dir.file("t.tf2d");
  writeText(tf2d, "transfer function definition.2D :\nnode: type: 2 1 color: 255 128 0 200\n    position: 40 0 150 256\n"
                  "node: type: 2 0 color: 0 128 255 60\n    position: 0 100 256 156\nend TFD\n");
  bool haveGl = true;
  for (const std::string mode : {"iso", "dvr-shaded", "gm-modulated", "gm2d", "lh", "fs"}) {
    for (const char* engine : {"", " --reference"}) {
      if (!*engine && !haveGl) continue;
      const std::string common = " render " + scan + " --mode " + mode +
                                 " --size 40 32 --camera 30 20 1.8 --jitter --clip 2 2 2 30 25 17" + engine +
                                 (mode == "gm2d" || mode == "lh" || mode == "fs" ? " --tf2d " + tf2d : "");
      std::vector<unsigned char> first;
      for (int threads : {1, 2, 16}) {
        const std::string out = dir.file(mode + std::to_string(threads) + (*engine ? "r" : "g") + ".png");
        const RunResult r = runCtvdb("--threads " + std::to_string(threads) + common + " --out " + out);
        if (!*engine && !glPresent(!glMissingIn(r.exitCode, r.err), r.err)) {
          haveGl = false;
          break;
        }
        ASSERT_EQ(r.exitCode, 0) << mode << engine << ": " << r.err;
        const auto png = readBytes(out);
        if (threads == 1) first = png;
        else EXPECT_TRUE(png == first) << mode << engine << ", " << threads << " threads";
      }
    }
  }
}

// `bench render --compare-shaders B`: each mode's frames alternate between the shaders in use and
// B's; a B whose 1D classification halves the red differs in the TF modes only.
TEST(RenderCommand, BenchComparesTwoShaderFolders) {
  TempDir dir;
  const std::string scan = writeRampScan(dir);
  const std::string other = dir.file("shaders_b");
  std::filesystem::copy(std::string(CTVDB_SOURCE_DIR) + "/shaders", other);
  std::string unit = readText(other + "/classify_1d.glsl");
  const std::string lookup = "return texture(uTransfer,";
  ASSERT_NE(unit.find(lookup), std::string::npos);
  unit.replace(unit.find(lookup), lookup.size(), "return vec4(0.5, 1.0, 1.0, 1.0) * texture(uTransfer,");
  std::ofstream(other + "/classify_1d.glsl") << unit;
  const RunResult r = runCtvdb("bench render " + scan + " --no-cache --size 32 24 --frames 2 --no-vtk --json --compare-shaders " + other);
  if (!glPresent(!glMissingIn(r.exitCode, r.err), r.err)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["compare_shaders"];
  for (const char* mode : {"iso", "dvr", "dvr-shaded", "gm-modulated"}) {
    ASSERT_TRUE(j.contains(mode)) << mode;
    EXPECT_GT(j[mode]["ms_a"].get<double>(), 0.0) << mode;
    EXPECT_GT(j[mode]["ms_b"].get<double>(), 0.0) << mode;
    EXPECT_NEAR(j[mode]["b_over_a"].get<double>(), j[mode]["ms_b"].get<double>() / j[mode]["ms_a"].get<double>(), 1e-9);
  }
  EXPECT_TRUE(j["iso"]["identical_images"].get<bool>());  // iso does not classify by the 1D TF
  for (const char* mode : {"dvr", "dvr-shaded", "gm-modulated"}) {
    EXPECT_FALSE(j[mode]["identical_images"].get<bool>()) << mode;
    EXPECT_LT(j[mode]["psnr_b_against_a"].get<double>(), 40.0) << mode;
  }
}
