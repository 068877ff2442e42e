// The lh and fs render modes (thesis §3.4.2, §3.5.2): the composed shaders' units, the CPU
// reference's fs semantics (pores by the 2D TF, the rest by the 1D TF), and the GL raycaster
// against the reference (PSNR) on a small phantom with pores. The GL tests skip where no EGL /
// GL 4.5 core context can be made.
#include <gtest/gtest.h>

#include "tests/gpu/gl_test_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "gpu/aux_volumes.h"
#include "gpu/egl_context.h"
#include "gpu/gl_raycaster.h"
#include "gpu/reference_raycaster.h"
#include "io/memory_source.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/pore_defaults.h"

namespace ctvdb::gpu {
namespace {

// A block of material in air with four spherical pores and a bore open to the outside, smooth
// edges (about two voxels), anisotropic spacing, dims not multiples of a brick.
sparse::Volume porousPhantom() {
  io::ScanInfo info;
  info.dims = {60, 56, 50};
  info.type = io::VoxelType::UInt16;
  info.spacing = {0.5, 0.5, 0.6};
  info.origin = {-3.0, 2.0, 1.0};
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  const double pores[4][4] = {{24, 24, 24, 5}, {40, 33, 20, 3.5}, {20, 37, 33, 4}, {39, 18, 31, 2.5}};
  for (int z = 0; z < 50; ++z)
    for (int y = 0; y < 56; ++y)
      for (int x = 0; x < 60; ++x) {
        const double dx = std::max(8.0 - x, x - 52.0), dy = std::max(8.0 - y, y - 48.0), dz = std::max(7.0 - z, z - 43.0);
        double d = std::max(dx, std::max(dy, dz));
        const double bore = 5.0 - std::hypot(x - 31.0, y - 28.0);
        d = std::max(d, z > 28 ? bore : -1e9);
        for (const auto& p : pores)
          d = std::max(d, p[3] - std::sqrt((x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2])));
        const double inside = 0.5 - 0.5 * std::tanh(d / 1.2);
        const double noise = 300.0 * std::sin(0.9 * x + 1.7 * y + 2.3 * z);
        v[(static_cast<std::size_t>(z) * 56 + y) * 60 + x] =
            static_cast<std::uint16_t>(std::clamp(2000.0 + 38000.0 * inside + noise * inside, 0.0, 65535.0));
      }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "porous-phantom");
  return sparse::ingest(source);
}

struct Scene {
  sparse::Volume volume;
  sparse::LeafStats stats;
  LhPairVolume lh;
  SizeBinVolume bins;
  std::int64_t poreVoxels = 0;  // voxels with a size bin 1..254
};

const Scene& scene() {
  static const Scene s = [] {
    Scene r{porousPhantom(), {}, {}, {}, 0};
    r.stats = sparse::computeLeafStats(r.volume);
    const sparse::Histograms h = sparse::computeHistograms(r.volume, r.stats.gradientMax);
    r.lh = denseLhPair(sparse::computeLh(r.volume, sparse::LhOptions{}, nullptr, &h));
    const sparse::PoreSettings ps = sparse::derivePoreSettings(h, r.volume.scan().voxelCount());
    r.bins = denseSizeBins(sparse::computeFeatureSize(r.volume, r.stats, ps.features));
    for (auto b : r.bins.bins) r.poreVoxels += b >= 1 && b <= 254;
    return r;
  }();
  return s;
}

// LH: the material side of a boundary (first high, second low) red, the air side (first low,
// second high) blue, the homogeneous diagonal clear. Canvas y is from the top: second > 1/2 is
// canvas y < 128.
io::TransferFunction2D lhTf() {
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Gauss, 150, 150, 200, 200, {1.0, 0.3, 0.2, 0.6}),
                io::Widget::make(io::WidgetKind::Gauss, -90, -90, 200, 200, {0.2, 0.4, 1.0, 0.4})};
  return tf;
}

// fs: sizes in two colours (small pores green, larger ones orange), any density.
io::TransferFunction2D fsTf() {
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {0.2, 1.0, 0.3, 0.5}),
                io::Widget::make(io::WidgetKind::Peak, 0, 0, 256, 250, {1.0, 0.6, 0.1, 0.8})};
  return tf;
}

// Clear below 0.9 (every pore voxel and every sample whose nearest voxel is a pore voxel is
// darker), opaque grey material above.
io::TransferFunction1D denseOnly() {
  io::TransferFunction1D tf;
  tf.points = {{0.0, {0.8, 0.8, 0.8, 0.0}}, {0.9, {0.8, 0.8, 0.8, 0.0}}, {0.97, {0.85, 0.8, 0.75, 0.9}},
               {1.0, {0.9, 0.9, 0.9, 0.9}}};
  return tf;
}

render::RenderParams frame(render::RenderMode mode) {
  render::RenderParams p;
  p.mode = mode;
  p.width = p.height = 96;
  return p;
}

double coverage(const Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += img.rgba[i] || img.rgba[i + 1] || img.rgba[i + 2];
  return double(n) / (img.rgba.size() / 4);
}

const render::RenderMode kLhFsModes[] = {render::RenderMode::Lh, render::RenderMode::LhShaded, render::RenderMode::Fs, render::RenderMode::FsShaded};

TEST(LhFsModes, NamesAndShading) {
  for (render::RenderMode m : kLhFsModes) {
    render::RenderMode parsed = render::RenderMode::Iso;
    EXPECT_TRUE(render::parseRenderMode(toString(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  EXPECT_FALSE(render::isShaded(render::RenderMode::Lh));
  EXPECT_TRUE(render::isShaded(render::RenderMode::LhShaded));
  EXPECT_FALSE(render::isShaded(render::RenderMode::Fs));
  EXPECT_TRUE(render::isShaded(render::RenderMode::FsShaded));
  EXPECT_TRUE(render::isLh(render::RenderMode::LhShaded) && render::isFs(render::RenderMode::Fs) && !render::isLh(render::RenderMode::Gm2d) && !render::isFs(render::RenderMode::Dvr));
}

TEST(LhFsModes, ComposedShadersHoldTheirClassifyUnit) {
  render::RenderParams p;
  p.clip.enabled = true;
  p.mode = render::RenderMode::Lh;
  const std::string lh = composedShaderSource(p);
  EXPECT_NE(lh.find("unit: classify_2d_lh.glsl"), std::string::npos);
  EXPECT_NE(lh.find("unit: gradient.glsl"), std::string::npos);  // GM modulation
  EXPECT_NE(lh.find("#define MODE_LH"), std::string::npos);
  EXPECT_EQ(lh.find("unit: classify_1d.glsl"), std::string::npos);
  EXPECT_EQ(lh.find("unit: classify_2d_gm.glsl"), std::string::npos);
  EXPECT_EQ(lh.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(lh.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_EQ(lh.find("#define USE_SHADING"), std::string::npos);
  EXPECT_EQ(lh.find("uLight"), std::string::npos);
  p.mode = render::RenderMode::LhShaded;
  const std::string lhShaded = composedShaderSource(p);
  EXPECT_NE(lhShaded.find("unit: classify_2d_lh.glsl"), std::string::npos);
  EXPECT_NE(lhShaded.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_NE(lhShaded.find("unit: clip_box.glsl"), std::string::npos);

  p.mode = render::RenderMode::Fs;
  const std::string fs = composedShaderSource(p);
  EXPECT_NE(fs.find("unit: classify_fs.glsl"), std::string::npos);
  EXPECT_NE(fs.find("unit: gradient.glsl"), std::string::npos);
  EXPECT_NE(fs.find("#define MODE_FS"), std::string::npos);
  EXPECT_EQ(fs.find("unit: classify_2d_lh.glsl"), std::string::npos);
  EXPECT_EQ(fs.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(fs.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_EQ(fs.find("#define USE_SHADING"), std::string::npos);
  EXPECT_EQ(fs.find("uLight"), std::string::npos);
  p.mode = render::RenderMode::FsShaded;
  const std::string fsShaded = composedShaderSource(p);
  EXPECT_NE(fsShaded.find("unit: classify_fs.glsl"), std::string::npos);
  EXPECT_NE(fsShaded.find("unit: shade_phong.glsl"), std::string::npos);
}

TEST(LhFsReference, ThePhantomHasPoresAndBoundaries) {
  const Scene& s = scene();
  std::printf("[ scene ] %lld pore voxels of %lld\n", static_cast<long long>(s.poreVoxels),
              static_cast<long long>(s.volume.scan().voxelCount()));
  EXPECT_GT(s.poreVoxels, 300);
  EXPECT_LT(s.poreVoxels, s.volume.scan().voxelCount() / 20);
  std::int64_t moved = 0;
  for (std::size_t i = 0; i < s.lh.values.size(); i += 2) moved += s.lh.values[i] != s.lh.values[i + 1];
  EXPECT_GT(moved, 1000);
}

// A red 2D TF over the whole canvas and a transparent 1D TF: the pores, and only they, show.
TEST(LhFsReference, FsShowsOnlyThePores) {
  const Scene& s = scene();
  io::TransferFunction2D red;
  red.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 0, 0, 0.6})};
  const io::TransferFunction1D clear;  // no points: transparent
  AuxVolumes aux;
  aux.sizeBins = &s.bins;
  const Image img = renderReference(s.volume, clear, red, s.stats.gradientMax, frame(render::RenderMode::Fs), aux);
  EXPECT_GT(coverage(img), 0.01);
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) EXPECT_EQ(img.rgba[i + 1] | img.rgba[i + 2], 0) << i / 4;
  // Without tagged voxels nothing shows.
  SizeBinVolume none = s.bins;
  std::fill(none.bins.begin(), none.bins.end(), std::uint8_t(0));
  aux.sizeBins = &none;
  EXPECT_EQ(coverage(renderReference(s.volume, clear, red, s.stats.gradientMax, frame(render::RenderMode::Fs), aux)), 0.0);
}

// A transparent 2D TF: the fs image is the 1D-only rendering (the pores are clear in the 1D TF).
TEST(LhFsReference, FsWithAClear2dTfIsThe1dRendering) {
  const Scene& s = scene();
  const io::TransferFunction2D clear2d;
  const io::TransferFunction1D tf = denseOnly();
  AuxVolumes aux;
  aux.sizeBins = &s.bins;
  SizeBinVolume none = s.bins;
  std::fill(none.bins.begin(), none.bins.end(), std::uint8_t(0));
  AuxVolumes untagged;
  untagged.sizeBins = &none;
  for (render::RenderMode m : {render::RenderMode::Fs, render::RenderMode::FsShaded}) {
    const Image fs = renderReference(s.volume, tf, clear2d, s.stats.gradientMax, frame(m), aux);
    EXPECT_GT(coverage(fs), 0.05);
    EXPECT_EQ(maxDifference(fs, renderReference(s.volume, tf, clear2d, s.stats.gradientMax, frame(m), untagged)), 0)
        << toString(m);
  }
  // fs-shaded of untagged samples is gm-modulated.
  const Image fs = renderReference(s.volume, tf, clear2d, s.stats.gradientMax, frame(render::RenderMode::FsShaded), aux);
  EXPECT_EQ(maxDifference(fs, renderReference(s.volume, tf, s.stats.gradientMax, frame(render::RenderMode::GmModulated))), 0);
}

using LhFsGlTest = GlContextTest;

void expectMatches(GlRaycaster& gl, const io::TransferFunction1D& tf, const io::TransferFunction2D& tf2d,
                   const render::RenderParams& p, const char* what) {
  const Scene& s = scene();
  AuxVolumes aux;
  aux.lh = &s.lh;
  aux.sizeBins = &s.bins;
  const Image ref = renderReference(s.volume, tf, tf2d, s.stats.gradientMax, p, aux);
  const Image img = gl.render(p);
  const double db = psnr(ref, img);
  EXPECT_GT(coverage(ref), 0.02) << what << " " << toString(p.mode) << ": the frame shows (almost) nothing";
  EXPECT_GE(db, 40.0) << what << " " << toString(p.mode) << ": PSNR " << db << " dB, max diff " << maxDifference(ref, img);
  std::printf("[ psnr ] %-10s %-10s %6.2f dB (max diff %d, coverage %.2f)\n", what, toString(p.mode), db,
              maxDifference(ref, img), coverage(ref));
}

TEST_F(LhFsGlTest, LhAndFsMatchReference) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats);
  gl.setLhVolume(s.lh);
  gl.setFeatureSize(s.bins);
  const io::TransferFunction1D part = io::transferFunctionPreset("part-translucent");
  gl.setTransferFunction(part);
  for (render::RenderMode m : {render::RenderMode::Lh, render::RenderMode::LhShaded}) {
    gl.setTransferFunction2D(lhTf());
    expectMatches(gl, part, lhTf(), frame(m), "phantom");
  }
  for (render::RenderMode m : {render::RenderMode::Fs, render::RenderMode::FsShaded}) {
    gl.setTransferFunction2D(fsTf());
    expectMatches(gl, part, fsTf(), frame(m), "phantom");
  }
  // Clipped (illuminated layer in the shaded modes), jittered, a finer step.
  for (render::RenderMode m : kLhFsModes) {
    render::RenderParams p = frame(m);
    p.clip.enabled = true;
    p.clip.min = {0, 24, 0};
    p.clip.max = {59, 55, 49};
    p.clip.layer = 1.0;
    p.jitter = true;
    p.stepVoxels = 0.7;
    p.camera.azimuthDeg = -60;
    const io::TransferFunction2D tf2d = render::isLh(m) ? lhTf() : fsTf();
    gl.setTransferFunction2D(tf2d);
    expectMatches(gl, part, tf2d, p, "clip");
  }
}

TEST_F(LhFsGlTest, FsShowsOnlyThePoresAndAClear2dTfIsThe1dRendering) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats);
  gl.setFeatureSize(s.bins);
  io::TransferFunction2D red;
  red.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 0, 0, 0.6})};
  gl.setTransferFunction(io::TransferFunction1D{});
  gl.setTransferFunction2D(red);
  const Image pores = gl.render(frame(render::RenderMode::Fs));
  EXPECT_GT(coverage(pores), 0.01);
  int notRed = 0;
  for (std::size_t i = 0; i < pores.rgba.size(); i += 4) notRed += (pores.rgba[i + 1] | pores.rgba[i + 2]) != 0;
  EXPECT_EQ(notRed, 0);
  SizeBinVolume none = s.bins;
  std::fill(none.bins.begin(), none.bins.end(), std::uint8_t(0));
  gl.setFeatureSize(none);
  EXPECT_EQ(coverage(gl.render(frame(render::RenderMode::Fs))), 0.0);

  // A clear 2D TF: the same image as with no pores tagged (the 1D-only rendering), and for
  // fs-shaded close to gm-modulated with the same 1D TF.
  gl.setTransferFunction(denseOnly());
  gl.setTransferFunction2D(io::TransferFunction2D{});
  for (render::RenderMode m : {render::RenderMode::Fs, render::RenderMode::FsShaded}) {
    gl.setFeatureSize(none);
    const Image only1d = gl.render(frame(m));
    gl.setFeatureSize(s.bins);
    const Image fs = gl.render(frame(m));
    EXPECT_GT(coverage(fs), 0.05);
    EXPECT_EQ(maxDifference(fs, only1d), 0) << toString(m);
  }
  const double db = psnr(gl.render(frame(render::RenderMode::FsShaded)), gl.render(frame(render::RenderMode::GmModulated)));
  std::printf("[ psnr ] fs-shaded (clear 2D TF) vs gm-modulated: %.2f dB\n", db);
  EXPECT_GE(db, 50.0);
}

TEST_F(LhFsGlTest, ModesWithoutTheirVolumeThrow) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats);
  EXPECT_THROW(gl.render(frame(render::RenderMode::Lh)), std::logic_error);
  EXPECT_THROW(gl.render(frame(render::RenderMode::FsShaded)), std::logic_error);
}

}  // namespace
}  // namespace ctvdb::gpu

namespace ctvdb::gpu {
namespace {

// Culling in the lh and fs modes (gpu/block_culling_lh_fs.h): fewer leaves active than without,
// and the same image to the grey level.
TEST_F(LhFsGlTest, CullingLeavesTheImageUnchanged) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats);
  gl.setLhVolume(s.lh);
  gl.setFeatureSize(s.bins);
  io::TransferFunction2D red;
  red.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 0, 0, 0.6})};
  // Every leaf of this small phantom neighbours a boundary, whose LH pairs span the whole range in
  // both values, so the lh TFs keep every leaf here: checked for the image only (the culling
  // itself below, on a ball in air).
  io::TransferFunction2D airLike;
  airLike.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 216, 40, 40, {0.3, 0.5, 1, 0.2})};
  struct Case {
    render::RenderMode mode;
    io::TransferFunction1D tf;
    io::TransferFunction2D tf2d;
    bool culls;
  };
  const Case cases[] = {{render::RenderMode::Lh, io::TransferFunction1D{}, airLike, false},
                        {render::RenderMode::LhShaded, io::TransferFunction1D{}, lhTf(), false},
                        {render::RenderMode::Fs, io::TransferFunction1D{}, red, true},  // the pores only
                        {render::RenderMode::FsShaded, io::TransferFunction1D{}, fsTf(), true},
                        {render::RenderMode::FsShaded, denseOnly(), fsTf(), false}};
  const std::int64_t leaves = s.stats.size();
  for (const Case& c : cases) {
    gl.setTransferFunction(c.tf);
    gl.setTransferFunction2D(c.tf2d);
    render::RenderParams p = frame(c.mode);
    gl.setCulling(true);
    const Image culled = gl.render(p);
    const std::int64_t activeLeaves = gl.atlas().stats().activeLeaves;
    gl.setCulling(false);
    const Image all = gl.render(p);
    EXPECT_EQ(gl.atlas().stats().activeLeaves, leaves);
    std::printf("[ culling ] %-9s active leaves %lld of %lld\n", toString(c.mode), static_cast<long long>(activeLeaves),
                static_cast<long long>(leaves));
    if (c.culls) { EXPECT_LT(activeLeaves, leaves) << toString(c.mode); }
    EXPECT_GT(coverage(culled), 0.005) << toString(c.mode);
    EXPECT_EQ(maxDifference(culled, all), 0) << toString(c.mode);
  }
}


// LH culling on a ball in air: with the material's LH pairs only (both values high), the leaves
// whose neighbourhood is all air are culled, and the image is the unculled one.
TEST_F(LhFsGlTest, LhCullingLeavesOutTheAir) {
  io::ScanInfo info;
  info.dims = {56, 48, 40};
  info.type = io::VoxelType::UInt16;
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  for (int z = 0; z < 40; ++z)
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 56; ++x) {
        const double r = std::sqrt((x - 28.0) * (x - 28.0) + (y - 24.0) * (y - 24.0) + (z - 20.0) * (z - 20.0));
        v[(static_cast<std::size_t>(z) * 48 + y) * 56 + x] = static_cast<std::uint16_t>(2000 + 30000 * (0.5 - 0.5 * std::tanh((r - 9) / 1.2)));
      }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "ball");
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const sparse::Histograms h = sparse::computeHistograms(volume, stats.gradientMax);
  const LhPairVolume lh = denseLhPair(sparse::computeLh(volume, sparse::LhOptions{}, nullptr, &h));
  GlRaycaster gl(volume, stats);
  gl.setLhVolume(lh);
  io::TransferFunction2D material;  // first and second high: canvas x right, y top
  material.widgets = {io::Widget::make(io::WidgetKind::Solid, 200, 0, 56, 56, {1, 0.8, 0.5, 0.3})};
  gl.setTransferFunction2D(material);
  for (render::RenderMode m : {render::RenderMode::Lh, render::RenderMode::LhShaded}) {
    gl.setCulling(true);
    const Image culled = gl.render(frame(m));
    const std::int64_t active = gl.atlas().stats().activeLeaves;
    gl.setCulling(false);
    const Image all = gl.render(frame(m));
    std::printf("[ culling ] ball %-9s active leaves %lld of %lld\n", toString(m), static_cast<long long>(active),
                static_cast<long long>(stats.size()));
    EXPECT_LT(active, stats.size() * 3 / 4);
    EXPECT_GT(coverage(culled), 0.005);
    EXPECT_EQ(maxDifference(culled, all), 0) << toString(m);
  }
}

}  // namespace
}  // namespace ctvdb::gpu
