// `ctvdb render`: the CPU reference and the GL raycaster write the same picture (PSNR), the
// composed shader is dumped with only the units the mode uses, bad modes are refused. The GL
// parts skip where no OpenGL 4.5 context can be made.
#include <gtest/gtest.h>

#include <cmath>

#include "io/png_writer.h"
#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

std::string makeScan(const TempDir& dir) {
  const auto v = rampVolume(40, 30, 20);
  const std::string path = dir.file("part_40x30x20_uint16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}

double psnrRgb(const ctvdb::io::RgbImage& a, const ctvdb::io::RgbImage& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) se += (double(a.rgb[i]) - b.rgb[i]) * (double(a.rgb[i]) - b.rgb[i]);
  if (se == 0) return INFINITY;
  return 10.0 * std::log10(255.0 * 255.0 / (se / a.rgb.size()));
}

TEST(RenderCommand, GlMatchesTheReference) {
  TempDir dir;
  const std::string scan = makeScan(dir);
  for (const char* mode : {"iso", "dvr-shaded"}) {
    const std::string common = scan + " --mode " + mode + " --size 48 40 --camera 30 20 1.8";
    const RunResult ref = runCtvdb("render " + common + " --reference --out " + dir.file("ref.png"));
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    const RunResult gl = runCtvdb("render " + common + " --out " + dir.file("gl.png"));
    if (gl.exitCode != 0 && gl.err.find("OpenGL 4.5 unavailable") != std::string::npos) GTEST_SKIP() << gl.err;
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
  const RunResult r = runCtvdb("render " + makeScan(dir) + " --mode dvr --dump-shader");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("#version 450 core", 0), 0u);
  EXPECT_NE(r.out.find("unit: classify_1d.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(r.out.find("unit: jitter.glsl"), std::string::npos);
}

TEST(RenderCommand, RefusesUnknownModesAndMissingOutput) {
  TempDir dir;
  const std::string scan = makeScan(dir);
  EXPECT_NE(runCtvdb("render " + scan + " --mode mip --out " + dir.file("x.png")).exitCode, 0);
  EXPECT_NE(runCtvdb("render " + scan + " --mode dvr").exitCode, 0);
}

}  // namespace
