// The CPU reference raycaster on analytic phantoms: silhouettes against the camera's projection,
// the DVR integral against 1 - (1-a)^L, opacity correction, illuminated clipping, robustness,
// determinism, and the engine scan in every mode.
#include "gpu/reference_raycaster.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "io/memory_source.h"
#include "io/png_writer.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "tests/test_support.h"
#include "tests/prerequisites.h"

using namespace ctvdb;
using gpu::Image;
using render::RenderMode;
using render::RenderParams;

namespace {

sparse::Volume makeVolume(std::array<std::int64_t, 3> dims, const std::function<double(int, int, int)>& f) {
  io::ScanInfo info;
  info.dims = dims;
  info.type = io::VoxelType::UInt8;
  std::vector<std::uint8_t> v(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) v[i++] = static_cast<std::uint8_t>(std::lround(std::clamp(f(x, y, z), 0.0, 255.0)));
  io::MemorySource<std::uint8_t> source(info, v);
  return sparse::ingest(source);
}

// A sphere of radius r voxels at the scan's centre, antialiased over one voxel: the 100 level
// crossing is at radius r.
sparse::Volume sphere(int n, double r) {
  const double c = 0.5 * (n - 1);
  return makeVolume({n, n, n}, [=](int x, int y, int z) {
    const double d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
    return 200.0 * std::clamp(r - d + 0.5, 0.0, 1.0);
  });
}

sparse::Volume blob(int n) {
  const double c = 0.5 * (n - 1), s = n / 5.0;
  return makeVolume({n, n, n}, [=](int x, int y, int z) {
    const double d2 = (x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c);
    return 250.0 * std::exp(-d2 / (2 * s * s));
  });
}

double gmax(const sparse::Volume& v) { return sparse::computeLeafStats(v).gradientMax; }

render::RenderParams params(render::RenderMode mode, int w, int h) {
  render::RenderParams p;
  p.mode = mode;
  p.width = w;
  p.height = h;
  return p;
}

const std::uint8_t* px(const Image& im, int x, int y) { return &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4]; }
double grey(const Image& im, int x, int y) {
  const auto* p = px(im, x, y);
  return (p[0] + p[1] + p[2]) / 3.0;
}
// Pixels that differ from a black background.
int contentPixels(const Image& im) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += (px(im, x, y)[0] | px(im, x, y)[1] | px(im, x, y)[2]) != 0;
  return n;
}

}  // namespace

TEST(ReferenceRaycaster, SphereSilhouetteMatchesTheProjection) {
  const int n = 48;
  const double r = 14.0;
  const sparse::Volume vol = sphere(n, r);
  render::RenderParams p = params(render::RenderMode::Iso, 96, 96);
  p.isoValue = 100.0;
  p.stepVoxels = 0.5;
  p.camera.distance = 0.9;
  const Image im = gpu::renderReference(vol, io::TransferFunction1D{}, gmax(vol), p);
  // Expected: a sphere of radius r at distance D from the eye subtends asin(r / D).
  const double diag = n * std::sqrt(3.0), dist = p.camera.distance * diag;
  const double expected = std::tan(std::asin(r / dist)) / std::tan(0.5 * p.camera.fovYDeg * M_PI / 180.0) * (p.height / 2.0);
  double count = 0, cx = 0, cy = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (px(im, x, y)[0] > 0) {
        ++count;
        cx += x + 0.5;
        cy += y + 0.5;
      }
  ASSERT_GT(count, 0);
  EXPECT_NEAR(std::sqrt(count / M_PI), expected, 1.0);
  EXPECT_NEAR(cx / count, 48.0, 0.5);
  EXPECT_NEAR(cy / count, 48.0, 0.5);

  // DVR with an opaque TF shows the same disc.
  render::RenderParams q = p;
  q.mode = render::RenderMode::DvrShaded;
  const Image dvr = gpu::renderReference(vol, io::transferFunctionPreset("part"), gmax(vol), q);
  EXPECT_NEAR(std::sqrt(contentPixels(dvr) / M_PI), expected, 1.5);
}

TEST(ReferenceRaycaster, IsoSphereIsShadedBrighterAtTheCentre) {
  const sparse::Volume vol = sphere(40, 15.0);
  render::RenderParams p = params(render::RenderMode::Iso, 64, 64);
  p.isoValue = 100.0;
  p.camera.distance = 1.0;
  io::TransferFunction1D tf;
  tf.points = {{0.0, {0.5, 0.5, 0.5, 1.0}}};
  const Image im = gpu::renderReference(vol, tf, gmax(vol), p);
  const double centre = grey(im, 32, 32);
  EXPECT_GT(centre, 200.0);  // facing the headlight: 0.5 (ka + kd) + ks = 0.85
  // Towards the rim the surface turns away from the headlight.
  double rim = 0;
  int rimCount = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double d = std::hypot(x + 0.5 - 32, y + 0.5 - 32);
      if (d > 13 && d < 15 && px(im, x, y)[0] > 0) {
        rim += grey(im, x, y);
        ++rimCount;
      }
    }
  ASSERT_GT(rimCount, 10);
  EXPECT_LT(rim / rimCount, centre - 40.0);
  EXPECT_GT(grey(im, 32, 32), grey(im, 32, 40));
  EXPECT_GT(grey(im, 32, 40), grey(im, 32, 44));
}

TEST(ReferenceRaycaster, DvrOfConstantOpacityMatchesTheAnalyticIntegral) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 255);
  const sparse::Volume vol = makeVolume({32, 24, 20}, [&](int, int, int) { return u(rng); });
  io::TransferFunction1D tf;
  const double a = 0.05;
  tf.points = {{0.5, {1, 1, 1, a}}};
  for (double sv : {0.7, 1.3}) {
    SCOPED_TRACE(sv);
    render::RenderParams p = params(render::RenderMode::Dvr, 65, 65);
    p.camera.azimuthDeg = 0;
    p.camera.elevationDeg = 0;
    p.stepVoxels = sv;
    const Image im = gpu::renderReference(vol, tf, gmax(vol), p);
    // The centre ray runs along -X through 32 voxels: ceil(32 / sv) samples of 1 - (1-a)^sv.
    const double samples = std::ceil(32.0 / sv);
    const double discrete = 1.0 - std::pow(1.0 - a, samples * sv);
    const double analytic = 1.0 - std::pow(1.0 - a, 32.0);
    EXPECT_NEAR(px(im, 32, 32)[0], discrete * 255.0, 0.51);
    EXPECT_NEAR(px(im, 32, 32)[0], analytic * 255.0, 255.0 * (std::pow(1 - a, 32.0) - std::pow(1 - a, 32.0 + sv)) + 0.51);
    EXPECT_EQ(px(im, 32, 32)[3], 255);
  }
}

TEST(ReferenceRaycaster, OpacityCorrectionMakesTheStepSizeNearlyIrrelevant) {
  const sparse::Volume vol = blob(40);
  const auto tf = io::transferFunctionPreset("part-translucent");
  std::vector<Image> images;
  for (double sv : {0.5, 1.0, 2.0}) {
    render::RenderParams p = params(render::RenderMode::Dvr, 64, 64);
    p.stepVoxels = sv;
    images.push_back(gpu::renderReference(vol, tf, gmax(vol), p));
  }
  ASSERT_GT(contentPixels(images[1]), 200);
  EXPECT_LE(gpu::maxDifference(images[0], images[1]), 4);
  EXPECT_LE(gpu::maxDifference(images[1], images[2]), 6);
  EXPECT_GT(gpu::psnr(images[0], images[1]), 40.0);
  EXPECT_GT(gpu::psnr(images[1], images[2]), 35.0);
  // Without correction the step size would matter: doubling the opacity per sample is visible.
  render::RenderParams p = params(render::RenderMode::Dvr, 64, 64);
  io::TransferFunction1D thicker = tf;
  for (auto& cp : thicker.points) cp.rgba[3] = 1 - (1 - cp.rgba[3]) * (1 - cp.rgba[3]);
  EXPECT_GT(gpu::maxDifference(images[1], gpu::renderReference(vol, thicker, gmax(vol), p)), 10);
}

TEST(ReferenceRaycaster, IlluminatedClippingLightsTheCutFaceUniformly) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> noise(-30, 30);
  const sparse::Volume vol = makeVolume({40, 40, 40}, [&](int x, int y, int z) {
    const bool in = x >= 4 && x <= 35 && y >= 4 && y <= 35 && z >= 4 && z <= 35;
    return in ? 150.0 + noise(rng) : 0.0;
  });
  io::TransferFunction1D tf;  // constant colour, opaque material: only the lighting varies
  tf.points = {{0.3, {0.8, 0.8, 0.8, 0.0}}, {0.4, {0.8, 0.8, 0.8, 1.0}}};
  render::RenderParams p = params(render::RenderMode::DvrShaded, 64, 64);
  p.camera.azimuthDeg = 0;
  p.camera.elevationDeg = 0;
  p.clip.enabled = true;
  p.clip.min = {0, 0, 0};
  p.clip.max = {20, 39, 39};  // cuts the cube at x = 20.5, facing the camera on +X
  const auto stddev = [](const Image& im) {
    double s = 0, s2 = 0;
    int n = 0;
    for (int y = 24; y < 40; ++y)
      for (int x = 24; x < 40; ++x) {
        const double g = grey(im, x, y);
        s += g;
        s2 += g * g;
        ++n;
      }
    const double m = s / n;
    return std::sqrt(std::max(0.0, s2 / n - m * m));
  };
  for (render::RenderMode mode : {render::RenderMode::DvrShaded, render::RenderMode::GmModulated, render::RenderMode::Iso}) {
    SCOPED_TRACE(static_cast<int>(mode));
    p.mode = mode;
    p.isoValue = 100.0;
    p.clip.illuminated = true;
    const Image lit = gpu::renderReference(vol, tf, gmax(vol), p);
    p.clip.illuminated = false;
    const Image plain = gpu::renderReference(vol, tf, gmax(vol), p);
    EXPECT_LT(stddev(lit), 1.5);
    EXPECT_GT(grey(lit, 32, 32), 200.0);  // the face looks at the headlight
    if (mode != render::RenderMode::GmModulated) { EXPECT_GT(stddev(plain), 8.0); }
    EXPECT_GT(gpu::maxDifference(lit, plain), 30);
  }
  // A thicker layer keeps the face normal deeper in; the face itself stays the same.
  p.mode = render::RenderMode::DvrShaded;
  p.clip.illuminated = true;
  p.clip.layer = 3.0;
  EXPECT_LT(stddev(gpu::renderReference(vol, tf, gmax(vol), p)), 1.5);
}

TEST(ReferenceRaycaster, ThinScanAndCameraInsideRenderCleanly) {
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> u(50, 200);
  const sparse::Volume thin = makeVolume({16, 16, 1}, [&](int, int, int) { return u(rng); });
  io::TransferFunction1D tf;
  tf.points = {{0.0, {1, 0.5, 0.2, 0.6}}, {1.0, {0.2, 0.5, 1, 0.9}}};
  for (render::RenderMode mode : {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated}) {
    SCOPED_TRACE(static_cast<int>(mode));
    render::RenderParams p = params(mode, 48, 48);
    p.isoValue = 100.0;
    p.camera.elevationDeg = 90.0;  // straight down onto the slab
    const Image im = gpu::renderReference(thin, tf, gmax(thin), p);
    EXPECT_GT(contentPixels(im), 100);
    p.camera.elevationDeg = 0.0;  // edge-on: the slab is one voxel thick
    EXPECT_NO_THROW(gpu::renderReference(thin, tf, gmax(thin), p));
  }
  const sparse::Volume vol = blob(32);
  for (render::RenderMode mode : {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated}) {
    SCOPED_TRACE(static_cast<int>(mode));
    render::RenderParams p = params(mode, 48, 48);
    p.isoValue = 60.0;
    p.camera.distance = 0.05;  // the eye is inside the box, near the blob's centre
    const Image im = gpu::renderReference(vol, io::transferFunctionPreset("part-translucent"), gmax(vol), p);
    if (mode != render::RenderMode::GmModulated) { EXPECT_EQ(contentPixels(im), 48 * 48); }  // in the blob: every ray sees it
    p.clip.enabled = true;
    p.clip.min = {10, 10, 10};
    p.clip.max = {20, 20, 20};
    EXPECT_NO_THROW(gpu::renderReference(vol, io::transferFunctionPreset("part"), gmax(vol), p));
  }
}

TEST(ReferenceRaycaster, IndependentOfTheThreadCount) {
  const sparse::Volume vol = blob(40);
  render::RenderParams p = params(render::RenderMode::DvrShaded, 64, 64);
  p.jitter = true;
  const auto tf = io::transferFunctionPreset("part-translucent");
  Image one, two;
  tbb::task_arena(1).execute([&] { one = gpu::renderReference(vol, tf, gmax(vol), p); });
  tbb::task_arena(2).execute([&] { two = gpu::renderReference(vol, tf, gmax(vol), p); });
  EXPECT_EQ(one.rgba, two.rgba);
  EXPECT_EQ(gpu::psnr(one, two), std::numeric_limits<double>::infinity());
  EXPECT_EQ(gpu::maxDifference(one, two), 0);
}

TEST(ReferenceRaycaster, JitterIsSmallAndDeterministic) {
  const sparse::Volume vol = blob(40);
  const auto tf = io::transferFunctionPreset("part-translucent");
  render::RenderParams p = params(render::RenderMode::DvrShaded, 64, 64);
  const Image plain = gpu::renderReference(vol, tf, gmax(vol), p);
  p.jitter = true;
  const Image a = gpu::renderReference(vol, tf, gmax(vol), p);
  const Image b = gpu::renderReference(vol, tf, gmax(vol), p);
  p.jitterSeed = 2;
  const Image c = gpu::renderReference(vol, tf, gmax(vol), p);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_GT(gpu::maxDifference(plain, a), 0);
  EXPECT_GT(gpu::maxDifference(a, c), 0);
  EXPECT_GT(gpu::psnr(plain, a), 35.0);
  EXPECT_GT(gpu::psnr(a, c), 35.0);
}

TEST(ReferenceRaycaster, PsnrAndMaxDifference) {
  Image a, b;
  a.width = b.width = 2;
  a.height = b.height = 1;
  a.rgba = {10, 20, 30, 255, 0, 0, 0, 255};
  b.rgba = {10, 20, 33, 0, 0, 0, 0, 255};
  EXPECT_EQ(gpu::maxDifference(a, b), 255);  // alpha counts
  EXPECT_NEAR(gpu::psnr(a, b), 10 * std::log10(255.0 * 255.0 / (9.0 / 6.0)), 1e-9);  // RGB only
  b.width = 1;
  EXPECT_THROW(gpu::psnr(a, b), std::invalid_argument);
}

namespace {
const std::string kEngine = std::string(CTVDB_SHARED_DATA) + "/engine/engine_256x256x128_uint8.raw";

sparse::Volume loadEngine() {
  io::ScanInfo info;
  info.dims = {256, 256, 128};
  info.type = io::VoxelType::UInt8;
  const auto bytes = test::readBytes(kEngine);
  io::MemorySource<std::uint8_t> source(info, std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
  return sparse::ingest(source);
}
}  // namespace

TEST(ReferenceRaycaster, EngineRendersInEveryMode) {
  if (!test::sharedDataPresent(kEngine)) GTEST_SKIP() << "missing " << kEngine;
  const sparse::Volume vol = loadEngine();
  const double g = gmax(vol);
  for (render::RenderMode mode : {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated}) {
    SCOPED_TRACE(static_cast<int>(mode));
    render::RenderParams p = params(mode, 96, 96);
    p.isoValue = 110.0;
    const Image im = gpu::renderReference(vol, io::transferFunctionPreset("part"), g, p);
    EXPECT_GT(contentPixels(im), 96 * 96 / 10);
    EXPECT_LT(contentPixels(im), 96 * 96);  // the corners show the background
  }
}

// Timings for the report: --gtest_also_run_disabled_tests --gtest_filter='*Timing*'.
TEST(ReferenceRaycaster, DISABLED_EngineTiming512) {
  if (!test::sharedDataPresent(kEngine)) GTEST_SKIP() << "missing " << kEngine;
  const sparse::Volume vol = loadEngine();
  const double g = gmax(vol);
  for (render::RenderMode mode : {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated}) {
    for (const char* tfName : {"part", "part-translucent"}) {
      render::RenderParams p = params(mode, 512, 512);
      p.isoValue = 110.0;
      const auto t0 = std::chrono::steady_clock::now();
      const Image im = gpu::renderReference(vol, io::transferFunctionPreset(tfName), g, p);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("engine 512x512 mode %d tf %s: %.0f ms (%d content pixels)\n", static_cast<int>(mode), tfName, ms,
                  contentPixels(im));
      if (const char* dir = std::getenv("CTVDB_REF_PNG_DIR")) {  // to look at the images
        io::RgbImage rgb;
        rgb.resize(im.width, im.height);
        for (int y = 0; y < im.height; ++y)
          for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) rgb.pixel(x, y)[c] = px(im, x, y)[c];
        io::writePng(std::string(dir) + "/engine_" + std::to_string(static_cast<int>(mode)) + "_" + tfName + ".png", rgb);
      }
      if (mode == render::RenderMode::Iso) break;
    }
  }
}

// gm2d (density x gradient magnitude, thesis §3.3.2): a 1D TF converted with
// fromTransferFunction1D renders as the 1D TF does in dvr (dvr-shaded): every LUT row is the 1D
// function, so only the lookup's entry positions differ (bin centres against i / 255).
TEST(ReferenceRaycaster, Gm2dOfAConverted1dTfMatchesDvr) {
  struct Case {
    const char* name;
    sparse::Volume volume;
  };
  std::vector<Case> cases;
  cases.push_back({"blob", blob(48)});
  cases.push_back({"sphere", sphere(40, 14)});
  if (test::sharedDataPresent(kEngine)) cases.push_back({"engine", loadEngine()});
  for (const Case& c : cases) {
    const double g = gmax(c.volume);
    const double vmin = c.volume.info().minValue, vmax = c.volume.info().maxValue;
    for (const char* preset : {"part", "part-translucent"}) {
      const io::TransferFunction1D tf = io::transferFunctionPreset(preset);
      const io::TransferFunction2D tf2d = io::fromTransferFunction1D(tf, vmin, vmax);
      for (int variant = 0; variant < 2; ++variant)
        for (auto [m1, m2] : {std::pair{render::RenderMode::Dvr, render::RenderMode::Gm2d}, std::pair{render::RenderMode::DvrShaded, render::RenderMode::Gm2dShaded}}) {
          SCOPED_TRACE(std::string(c.name) + " " + preset + " " + render::toString(m2) + (variant ? " clip+jitter" : ""));
          render::RenderParams p = params(m1, 80, 72);
          if (variant) {
            const auto& d = c.volume.scan().dims;
            p.clip.enabled = true;
            p.clip.min = {0, 0, 0};
            p.clip.max = {double(d[0] / 2), double(d[1] - 1), double(d[2] - 1)};
            p.clip.layer = 1.5;
            p.jitter = true;
            p.stepVoxels = 0.7;
            // Early termination at 0.98 is a threshold: the two tables differ by ~1e-3 in opacity
            // near the TF's kinks (entries at i / 255 against bin centres), which can move the
            // stop by a sample, up to (1 - 0.98) of the colour (measured: 4 grey levels on the
            // blob's cut with "part"). Stopping only at full opacity keeps the comparison exact.
            p.earlyTermination = 1.0;
          }
          const Image dvr = gpu::renderReference(c.volume, tf, g, p);
          p.mode = m2;
          const Image gm2d = gpu::renderReference(c.volume, tf2d, g, p);
          EXPECT_GT(contentPixels(dvr), 80 * 72 / 20);
          EXPECT_LE(gpu::maxDifference(dvr, gm2d), 1) << "PSNR " << gpu::psnr(dvr, gm2d);
          std::printf("[ gm2d=dvr ] %-7s %-17s %-12s %s max diff %d, PSNR %.2f dB\n", c.name, preset, render::toString(m2),
                      variant ? "clip+jitter" : "plain      ", gpu::maxDifference(dvr, gm2d), gpu::psnr(dvr, gm2d));
        }
    }
  }
}

// The gradient axis classifies: opaque at every density but only for |g| >= gradientMax / 4, a
// solid sphere shows as its boundary shell (a ring seen through the transparent inside), while
// the same colour for the material's low gradients fills the disc's interior.
TEST(ReferenceRaycaster, Gm2dClassifiesByGradientMagnitude) {
  const sparse::Volume vol = sphere(40, 14);
  const double g = gmax(vol);
  // Canvas y from the top: gradient row r covers (255 - r, 256 - r]; rows >= 64 are y < 192.
  io::TransferFunction2D high, low;
  high.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 192, {0.9, 0.9, 0.9, 0.1})};
  // The material's densities (t >= 0.5) at low gradients: the air (t = 0, g = 0) stays clear.
  low.widgets = {io::Widget::make(io::WidgetKind::Solid, 128, 192, 128, 64, {0.9, 0.9, 0.9, 0.1})};
  render::RenderParams p = params(render::RenderMode::Gm2d, 64, 64);
  p.camera.distance = 1.4;
  const Image shell = gpu::renderReference(vol, high, g, p);
  const Image inside = gpu::renderReference(vol, low, g, p);
  EXPECT_GT(contentPixels(shell), 64 * 64 / 10);
  // Through the centre: the shell twice (thin), the low-gradient interior (and air) a long way.
  EXPECT_GT(grey(inside, 32, 32), grey(shell, 32, 32) + 20);
  // The shell's rim, tangent to the boundary, is brighter than its centre.
  double rim = 0;
  for (int x = 0; x < 32; ++x) rim = std::max(rim, grey(shell, x, 32));
  EXPECT_GT(rim, grey(shell, 32, 32) + 20);
  // Shaded: the same coverage, Phong-lit.
  p.mode = render::RenderMode::Gm2dShaded;
  const Image lit = gpu::renderReference(vol, high, g, p);
  EXPECT_NEAR(contentPixels(lit), contentPixels(shell), 64 * 64 / 100);
  EXPECT_GT(gpu::maxDifference(lit, shell), 10);
  // No 2D TF (the 1D overload): nothing.
  p.mode = render::RenderMode::Gm2d;
  EXPECT_EQ(contentPixels(gpu::renderReference(vol, io::transferFunctionPreset("part"), g, p)), 0);
}
