// The GL raycaster against the CPU reference (PSNR), bricked against unbricked, skipping on
// against off, the composed shaders' units and the program cache. Skipped where no EGL /
// GL 4.5 core context can be made.
#include <gtest/gtest.h>

#include "tests/gpu/gl_test_fixture.h"
#include "tests/prerequisites.h"

#include "sparse/histogram.h"
#include "sparse/material_levels.h"

#include <cmath>
#include <fstream>
#include <memory>

#include "gpu/egl_context.h"
#include "gpu/gl_raycaster.h"
#include "gpu/raycast_program.h"
#include "gpu/reference_raycaster.h"
#include "io/memory_source.h"
#include "io/raw_reader.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/load_scan.h"

namespace ctvdb::gpu {
namespace {

const std::string kEngine = std::string(CTVDB_SHARED_DATA) + "/engine/engine_256x256x128_uint8.raw";

// A phantom-like part: a rounded block of material with a bore and spherical pores in air,
// smooth edges (about two voxels wide), anisotropic spacing, dims not multiples of a brick.
// The same part as int16 (stored with an offset) or float32 (R32F atlas): values - 20000.
sparse::Volume phantomVolume(io::VoxelType type = io::VoxelType::UInt16) {
  io::ScanInfo info;
  info.dims = {76, 70, 60};
  info.type = type;
  info.spacing = {0.5, 0.5, 0.6};
  info.origin = {-3.0, 2.0, 1.0};
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  const double pores[4][4] = {{30, 30, 30, 5}, {50, 40, 25, 3.5}, {25, 45, 40, 4}, {48, 22, 38, 2.5}};
  for (int z = 0; z < 60; ++z)
    for (int y = 0; y < 70; ++y)
      for (int x = 0; x < 76; ++x) {
        // Signed distance (voxels) to the block 10..66 x 10..60 x 8..52, minus bore and pores.
        const double dx = std::max(10.0 - x, x - 66.0), dy = std::max(10.0 - y, y - 60.0), dz = std::max(8.0 - z, z - 52.0);
        double d = std::max(dx, std::max(dy, dz));
        const double bore = 7.0 - std::hypot(x - 38.0, y - 35.0);
        d = std::max(d, z > 30 ? bore : -1e9);
        for (const auto& p : pores) d = std::max(d, p[3] - std::sqrt((x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2])));
        const double inside = 0.5 - 0.5 * std::tanh(d / 1.2);
        const double noise = 300.0 * std::sin(0.9 * x + 1.7 * y + 2.3 * z);
        v[(static_cast<std::size_t>(z) * 70 + y) * 76 + x] =
            static_cast<std::uint16_t>(std::clamp(2000.0 + 38000.0 * inside + noise * inside, 0.0, 65535.0));
      }
  if (type == io::VoxelType::Int16) {
    std::vector<std::int16_t> w(v.begin(), v.end());
    for (auto& x : w) x = static_cast<std::int16_t>(int(x) - 20000);
    io::MemorySource<std::int16_t> source(info, std::move(w), "phantom-int16");
    return sparse::ingest(source);
  }
  if (type == io::VoxelType::Float32) {
    std::vector<float> w(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) w[i] = float(v[i]) - 20000.0f;
    io::MemorySource<float> source(info, std::move(w), "phantom-float");
    return sparse::ingest(source);
  }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "phantom");
  return sparse::ingest(source);
}

sparse::Volume engineVolume() {
  sparse::LoadOptions o;
  o.raw.dims = {256, 256, 128};
  o.raw.type = io::VoxelType::UInt8;
  return sparse::loadScan(kEngine, o);
}

using GlTest = GlContextTest;

render::RenderParams smallFrame(render::RenderMode mode, double iso) {
  render::RenderParams p;
  p.mode = mode;
  p.width = p.height = 128;
  p.isoValue = iso;
  return p;
}

const render::RenderMode kModes[] = {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated};

// The share of pixels that are not the (black) background: the frame shows something.
double coverage(const Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += img.rgba[i] || img.rgba[i + 1] || img.rgba[i + 2];
  return double(n) / (img.rgba.size() / 4);
}

void expectMatchesReference(const sparse::Volume& volume, const io::TransferFunction1D& tf, const render::RenderParams& p,
                            GlRaycaster& gl, double gradientMax, const char* what) {
  const Image ref = renderReference(volume, tf, gradientMax, p);
  const Image img = gl.render(p);
  const double db = psnr(ref, img);
  EXPECT_GT(coverage(ref), 0.05) << what << " " << toString(p.mode) << ": the frame shows (almost) nothing";
  EXPECT_GE(db, 40.0) << what << " " << toString(p.mode) << ": PSNR " << db << " dB, max diff " << maxDifference(ref, img);
  std::printf("[ psnr ] %-12s %-13s %6.2f dB (max diff %d, coverage %.2f)\n", what, toString(p.mode), db,
              maxDifference(ref, img), coverage(ref));
}

TEST(ComposedShader, OnlyTheUnitsTheSceneUses) {
  render::RenderParams p;
  p.mode = render::RenderMode::Dvr;
  const std::string dvr = composedShaderSource(p);
  EXPECT_EQ(dvr.rfind("#version 450 core", 0), 0u);
  EXPECT_EQ(dvr.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(dvr.find("unit: gradient.glsl"), std::string::npos);
  EXPECT_EQ(dvr.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_EQ(dvr.find("unit: jitter.glsl"), std::string::npos);
  EXPECT_EQ(dvr.find("unit: iso_refine.glsl"), std::string::npos);
  EXPECT_NE(dvr.find("unit: occupancy_skip.glsl"), std::string::npos);
  EXPECT_NE(dvr.find("unit: classify_1d.glsl"), std::string::npos);
  p.skipping = false;
  EXPECT_EQ(composedShaderSource(p).find("unit: occupancy_skip.glsl"), std::string::npos);

  p.mode = render::RenderMode::DvrShaded;
  p.jitter = true;
  p.clip.enabled = true;
  p.clip.max = {10, 10, 10};
  const std::string full = composedShaderSource(p);
  EXPECT_NE(full.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_NE(full.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_NE(full.find("unit: jitter.glsl"), std::string::npos);
  EXPECT_NE(full.find("#define USE_ILLUMINATED_CLIP"), std::string::npos);

  p.mode = render::RenderMode::Iso;
  const std::string iso = composedShaderSource(p);
  EXPECT_NE(iso.find("unit: iso_refine.glsl"), std::string::npos);
  EXPECT_EQ(iso.find("unit: classify_1d.glsl"), std::string::npos);
  EXPECT_EQ(iso.find("unit: composite.glsl"), std::string::npos);

  // gm2d: the 2D classification and the gradient, but no lighting unit unless shaded.
  render::RenderParams g;
  g.mode = render::RenderMode::Gm2d;
  g.clip.enabled = true;
  g.clip.max = {10, 10, 10};
  const std::string gm2d = composedShaderSource(g);
  EXPECT_NE(gm2d.find("unit: classify_2d_gm.glsl"), std::string::npos);
  EXPECT_NE(gm2d.find("unit: gradient.glsl"), std::string::npos);
  EXPECT_EQ(gm2d.find("unit: classify_1d.glsl"), std::string::npos);
  EXPECT_EQ(gm2d.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_EQ(gm2d.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_EQ(gm2d.find("#define USE_SHADING"), std::string::npos);
  EXPECT_EQ(gm2d.find("uLight"), std::string::npos);
  g.mode = render::RenderMode::Gm2dShaded;
  const std::string gm2dShaded = composedShaderSource(g);
  EXPECT_NE(gm2dShaded.find("unit: classify_2d_gm.glsl"), std::string::npos);
  EXPECT_NE(gm2dShaded.find("unit: shade_phong.glsl"), std::string::npos);
  EXPECT_NE(gm2dShaded.find("unit: clip_box.glsl"), std::string::npos);
  EXPECT_NE(gm2dShaded.find("#define USE_ILLUMINATED_CLIP"), std::string::npos);
  EXPECT_EQ(composedShaderSource(p).find("unit: classify_2d_gm.glsl"), std::string::npos);
  p.mode = render::RenderMode::DvrShaded;
  EXPECT_EQ(composedShaderSource(p).find("unit: classify_2d_gm.glsl"), std::string::npos);
}

TEST_F(GlTest, ProgramCacheReusesPrograms) {
  ProgramCache cache;
  render::RenderParams p;
  const unsigned a = cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p));
  EXPECT_NE(a, 0u);
  EXPECT_EQ(cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p)), a);
  p.camera.azimuthDeg = 80;  // not part of the combination
  EXPECT_EQ(cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p)), a);
  EXPECT_EQ(cache.size(), 1u);
  p.mode = render::RenderMode::Iso;
  EXPECT_NE(cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p)), a);
  EXPECT_EQ(cache.size(), 2u);
}

TEST_F(GlTest, PhantomMatchesReferenceInEveryMode) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction1D tf = io::transferFunctionPreset("part-translucent");
  GlRaycaster gl(v, stats);
  gl.setTransferFunction(tf);
  for (render::RenderMode m : kModes) expectMatchesReference(v, tf, smallFrame(m, 21000), gl, stats.gradientMax, "phantom");
}

TEST_F(GlTest, PhantomClipJitterStepMatchReference) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction1D tf = io::transferFunctionPreset("part");
  GlRaycaster gl(v, stats);
  gl.setTransferFunction(tf);
  for (render::RenderMode m : kModes) {
    render::RenderParams p = smallFrame(m, 21000);
    p.clip.enabled = true;
    p.clip.min = {0, 35, 0};  // the camera (at -y) looks at the cut face
    p.clip.max = {75, 69, 69};
    p.clip.layer = 1.0;
    p.jitter = true;
    p.stepVoxels = 0.7;
    p.camera.azimuthDeg = -60;
    expectMatchesReference(v, tf, p, gl, stats.gradientMax, "phantom-clip");
    if (m == render::RenderMode::DvrShaded || m == render::RenderMode::Iso) {
      const Image lit = gl.render(p);
      p.clip.illuminated = false;
      EXPECT_GT(maxDifference(lit, gl.render(p)), 10) << toString(m) << ": the clip layer is not lit by the face";
      expectMatchesReference(v, tf, p, gl, stats.gradientMax, "phantom-cut");
    }
  }
}

TEST_F(GlTest, Int16AndFloatScansMatchReference) {
  for (io::VoxelType type : {io::VoxelType::Int16, io::VoxelType::Float32}) {
    const sparse::Volume v = phantomVolume(type);
    const sparse::LeafStats stats = sparse::computeLeafStats(v);
    const io::TransferFunction1D tf = io::transferFunctionPreset("part-translucent");
    GlRaycaster gl(v, stats);
    gl.setTransferFunction(tf);
    const char* what = type == io::VoxelType::Int16 ? "int16" : "float32";
    for (render::RenderMode m : {render::RenderMode::Iso, render::RenderMode::DvrShaded})
      expectMatchesReference(v, tf, smallFrame(m, 1000), gl, stats.gradientMax, what);
    render::RenderParams p = smallFrame(render::RenderMode::DvrShaded, 1000);
    p.gradient = render::GradientOperator::Precomputed;  // half floats hold a float scan's differences
    expectMatchesReference(v, tf, p, gl, stats.gradientMax, what);
  }
}

TEST_F(GlTest, SkippingDoesNotChangeTheImage) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats);
  gl.setTransferFunction(io::transferFunctionPreset("part-translucent"));
  for (render::RenderMode m : kModes) {
    render::RenderParams p = smallFrame(m, 21000);
    p.jitter = m == render::RenderMode::Dvr;
    const Image on = gl.render(p);
    p.skipping = false;
    const Image off = gl.render(p);
    EXPECT_EQ(maxDifference(on, off), 0) << toString(m);
  }
}

// Rays that miss the box of the active leaves are discarded before their first sample and show
// the background the frame was cleared to: with a background of its own (premultiplied by its
// alpha, as the shader composites it) the image equals skipping off's, whose rays all run, and
// the frame's corner (no ray meets the scan there) holds the background's bytes. Nothing active
// (a clear TF): every pixel the background.
TEST_F(GlTest, RaysMissingTheOccupiedBoxShowTheBackground) {
  const sparse::Volume v = phantomVolume();  // material 10..66 of 76 voxels: air leaves around it
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats);
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  const std::array<float, 4> bg{0.2f, 0.4f, 0.8f, 0.6f};  // no channel at a rounding tie
  for (render::RenderMode m : kModes)
    for (double azimuth : {35.0, 215.0}) {  // both sides of the part: each face of the box in view once
      render::RenderParams p = smallFrame(m, 21000);
      p.background = bg;
      p.camera.azimuthDeg = azimuth;
      p.camera.elevationDeg = azimuth < 90 ? 25 : -25;
      const Image on = gl.render(p);
      EXPECT_GT(coverage(on), 0.05) << toString(m);
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(on.rgba[c], std::lround(255.0 * (c < 3 ? bg[c] * bg[3] : bg[3]))) << toString(m) << " channel " << c;
      p.skipping = false;
      EXPECT_EQ(maxDifference(on, gl.render(p)), 0) << toString(m) << " azimuth " << azimuth;
    }
  io::TransferFunction1D clear = io::transferFunctionPreset("part");
  for (auto& point : clear.points) point.rgba[3] = 0;
  gl.setTransferFunction(clear);
  render::RenderParams p = smallFrame(render::RenderMode::DvrShaded, 0);
  p.background = bg;
  const Image none = gl.render(p);
  EXPECT_EQ(gl.atlas().stats().activeLeaves, 0);
  p.skipping = false;
  EXPECT_EQ(maxDifference(none, gl.render(p)), 0);
  for (std::size_t i = 0; i < none.rgba.size(); i += 4) ASSERT_EQ(none.rgba[i + 3], std::lround(255.0 * bg[3])) << i / 4;
}

// The identity layout (gpu/brick_atlas.h): a scan whose bricks all fit is laid out brick by brick,
// each in the slot of its own index, found without the page table, every brick uploaded at
// once. Its image is the paged atlas's within 1 of 255 (a sample's atlas coordinate, and so its
// rounding, moves with its slot); skipping does not change it, and a TF change uploads nothing.
TEST_F(GlTest, IdentityLayoutDrawsThePagedImage) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster identity(v, stats, 8), paged(v, stats, 8);  // leaf-sized bricks: many seams
  paged.atlas().allowIdentityLayout(false);
  const io::TransferFunction1D tf = io::transferFunctionPreset("part");
  identity.setTransferFunction(tf);
  paged.setTransferFunction(tf);
  identity.render(smallFrame(render::RenderMode::Dvr, 0));
  paged.render(smallFrame(render::RenderMode::Dvr, 0));
  ASSERT_TRUE(identity.atlas().identityLayout());
  ASSERT_FALSE(paged.atlas().identityLayout());
  const auto& bricks = identity.atlas().bricks();
  const std::int64_t all = std::int64_t(bricks[0]) * bricks[1] * bricks[2];
  EXPECT_EQ(identity.atlas().stats().residentBricks, all);
  EXPECT_EQ(identity.atlas().stats().atlasBytes, all * identity.atlas().stats().slotBytes);
  for (render::RenderMode m : kModes) {
    render::RenderParams p = smallFrame(m, 21000);
    const Image a = identity.render(p), b = paged.render(p);
    EXPECT_GT(coverage(a), 0.05) << toString(m);
    EXPECT_LE(maxDifference(a, b), 1) << toString(m);
    p.skipping = false;
    EXPECT_EQ(maxDifference(identity.render(p), a), 0) << toString(m);
  }
  identity.setTransferFunction(io::transferFunctionPreset("dense"));
  identity.render(smallFrame(render::RenderMode::Dvr, 0));
  EXPECT_EQ(identity.atlas().stats().uploadedBricks, 0);
  EXPECT_TRUE(identity.atlas().identityLayout());
}

TEST_F(GlTest, BrickedEqualsUnbricked) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction1D tf = io::transferFunctionPreset("part-translucent");
  GlRaycaster bricked(v, stats, 16);   // small bricks: every ray crosses many seams
  GlRaycaster whole(v, stats, 80);     // one brick covers the scan
  bricked.setTransferFunction(tf);
  whole.setTransferFunction(tf);
  for (render::RenderMode m : kModes) {
    render::RenderParams p = smallFrame(m, 21000);
    p.camera.azimuthDeg = 10;
    p.camera.elevationDeg = 5;
    const Image a = bricked.render(p), b = whole.render(p);
    EXPECT_LE(maxDifference(a, b), 1) << toString(m);
  }
  EXPECT_GT(bricked.atlas().stats().residentBricks, 20);
  EXPECT_EQ(whole.atlas().stats().residentBricks, 1);
}

// Precomputed central differences (one fetch of the gradient atlas) give the on-the-fly
// gradient's image, up to half-float and filtering rounding, in every mode that uses a gradient;
// at a coarse level (a small budget) too, where they differ by construction (one coarse texel
// either side, not one scan voxel) but only a little. The gradient atlas is counted in the slot.
TEST_F(GlTest, PrecomputedGradientsMatchCentralDifferences) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats, 16);
  gl.setTransferFunction(io::transferFunctionPreset("part-translucent"));
  const std::int64_t plainSlot = gl.atlas().stats().slotBytes;
  const render::RenderMode modes[] = {render::RenderMode::Iso, render::RenderMode::DvrShaded,
                                      render::RenderMode::GmModulated};
  for (render::RenderMode m : modes) {
    render::RenderParams p = smallFrame(m, 21000);
    p.camera.azimuthDeg = 25;
    const Image central = gl.render(p);
    p.gradient = render::GradientOperator::Precomputed;
    const Image precomputed = gl.render(p);
    EXPECT_TRUE(gl.atlas().gradients());
    EXPECT_NE(gl.atlas().gradientTexture(), 0u);
    const double db = psnr(central, precomputed);
    std::printf("[ gradient ] %-12s precomputed vs central %.1f dB, max diff %d\n", toString(m), db,
                maxDifference(central, precomputed));
    EXPECT_GT(db, 45.0) << toString(m);
    EXPECT_GT(coverage(precomputed), 0.05) << toString(m);
  }
  const std::int64_t texels = std::int64_t(gl.atlas().slotStride()) * gl.atlas().slotStride() * gl.atlas().slotStride();
  EXPECT_EQ(gl.atlas().stats().slotBytes, plainSlot + 8 * texels);
  EXPECT_EQ(gl.atlas().stats().atlasBytes % gl.atlas().stats().slotBytes, 0);

  // The fixed textures and six slots either way (too few for level 0): the same levels of detail.
  render::RenderParams p = smallFrame(render::RenderMode::DvrShaded, 21000);
  const std::int64_t fixed = gl.memoryStats().fixed();
  gl.setAtlasBudget(fixed + plainSlot * 6);
  const Image coarseCentral = gl.render(p);
  EXPECT_FALSE(gl.atlas().gradients());
  const int level = gl.atlas().stats().finestLevel();
  EXPECT_GT(level, 0);
  gl.setAtlasBudget(fixed + (plainSlot + 8 * texels) * 6);
  p.gradient = render::GradientOperator::Precomputed;
  const Image coarsePrecomputed = gl.render(p);
  EXPECT_EQ(gl.atlas().stats().finestLevel(), level);
  EXPECT_EQ(gl.atlas().stats().atlasBytes, 6 * (plainSlot + 8 * texels));
  const double db = psnr(coarseCentral, coarsePrecomputed);
  std::printf("[ gradient ] dvr-shaded at level %d: precomputed vs central %.1f dB\n", level, db);
  EXPECT_GT(db, 30.0);
}

TEST_F(GlTest, ResidentBricksAreNotUploadedAgain) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats);
  render::RenderParams p = smallFrame(render::RenderMode::Dvr, 0);
  p.width = p.height = 16;
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  gl.render(p);
  const auto first = gl.atlas().stats();
  EXPECT_GT(first.uploadedBricks, 0);
  EXPECT_GT(first.atlasBytes, 0);
  gl.setTransferFunction(io::transferFunctionPreset("dense"));
  gl.render(p);
  EXPECT_EQ(gl.atlas().stats().uploadedBricks, 0);  // the dense material's bricks are resident
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  gl.render(p);
  EXPECT_EQ(gl.atlas().stats().uploadedBricks, 0);
  EXPECT_EQ(gl.atlas().stats().residentBricks, first.residentBricks);
}

TEST_F(GlTest, EngineMatchesReferenceInEveryMode) {
  if (!test::sharedDataPresent(kEngine)) GTEST_SKIP() << "no " << kEngine;
  const sparse::Volume v = engineVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction1D tf = io::transferFunctionPreset("part-translucent");
  GlRaycaster gl(v, stats);
  gl.setTransferFunction(tf);
  for (render::RenderMode m : kModes) expectMatchesReference(v, tf, smallFrame(m, 100), gl, stats.gradientMax, "engine");
  render::RenderParams p = smallFrame(render::RenderMode::DvrShaded, 100);
  p.clip.enabled = true;
  p.clip.min = {0, 0, 0};
  p.clip.max = {255, 127, 127};
  p.clip.layer = 2.0;
  expectMatchesReference(v, tf, p, gl, stats.gradientMax, "engine-clip");
}

// The other real scans in ../shared/data: uint16 (walnut), uint8 (tooth), int16 with anisotropic
// spacing (headsq), each in every mode, with the iso value from their own histogram.
TEST_F(GlTest, SharedScansMatchReferenceInEveryMode) {
  struct Scan {
    std::string path;
    std::array<double, 3> spacing;
  };
  const std::string d = CTVDB_SHARED_DATA;
  const Scan scans[] = {{d + "/walnut/walnut_128x96x114_uint16.raw", {1, 1, 1}},
                        {d + "/tooth/tooth_103x94x161_uint8.raw", {1, 1, 1}},
                        {d + "/headsq/headsq_64x64x93_int16.raw", {3.2, 3.2, 1.5}}};
  int rendered = 0;
  for (const Scan& scan : scans) {
    if (!test::sharedDataPresent(scan.path)) continue;
    sparse::LoadOptions o;
    o.raw.spacing = scan.spacing;
    const sparse::Volume v = sparse::loadScan(scan.path, o);
    const sparse::LeafStats stats = sparse::computeLeafStats(v);
    const io::TransferFunction1D tf = io::transferFunctionPreset("part-translucent");
    const double iso = sparse::findMaterialLevels(sparse::computeHistograms(v, stats.gradientMax)).thresholds[0];
    GlRaycaster gl(v, stats);
    gl.setTransferFunction(tf);
    for (render::RenderMode m : kModes) {
      render::RenderParams p = smallFrame(m, iso);
      expectMatchesReference(v, tf, p, gl, stats.gradientMax, scan.path.c_str());
    }
    ++rendered;
  }
  if (rendered == 0) GTEST_SKIP() << "no shared scans";
}

}  // namespace
}  // namespace ctvdb::gpu

namespace ctvdb::gpu {
namespace {

// A 2D TF that uses the gradient axis: part-translucent converted, plus a bluish peak over the
// low and middle densities at high gradient magnitudes (the boundaries).
io::TransferFunction2D boundaryTf2d(const sparse::Volume& v) {
  io::TransferFunction2D tf =
      io::fromTransferFunction1D(io::transferFunctionPreset("part-translucent"), v.info().minValue, v.info().maxValue);
  tf.widgets.push_back(io::Widget::make(io::WidgetKind::Peak, 30, 0, 180, 170, {0.3, 0.5, 1.0, 0.12}));
  return tf;
}

const render::RenderMode kGm2dModes[] = {render::RenderMode::Gm2d, render::RenderMode::Gm2dShaded};

void expectGm2dMatchesReference(const sparse::Volume& volume, const io::TransferFunction2D& tf, const render::RenderParams& p,
                                GlRaycaster& gl, double gradientMax, const char* what) {
  const Image ref = renderReference(volume, tf, gradientMax, p);
  const Image img = gl.render(p);
  const double db = psnr(ref, img);
  EXPECT_GT(coverage(ref), 0.05) << what << " " << toString(p.mode) << ": the frame shows (almost) nothing";
  EXPECT_GE(db, 40.0) << what << " " << toString(p.mode) << ": PSNR " << db << " dB, max diff " << maxDifference(ref, img);
  std::printf("[ psnr ] %-12s %-13s %6.2f dB (max diff %d, coverage %.2f)\n", what, toString(p.mode), db,
              maxDifference(ref, img), coverage(ref));
}

// The key check on GL: a converted 1D TF in gm2d against the 1D TF in dvr (dvr-shaded).
void expectConvertedMatchesDvr(const sparse::Volume& v, GlRaycaster& gl, const io::TransferFunction1D& tf,
                               render::RenderParams p, const char* what) {
  gl.setTransferFunction(tf);
  gl.setTransferFunction2D(io::fromTransferFunction1D(tf, v.info().minValue, v.info().maxValue));
  for (auto [m1, m2] : {std::pair{render::RenderMode::Dvr, render::RenderMode::Gm2d}, std::pair{render::RenderMode::DvrShaded, render::RenderMode::Gm2dShaded}}) {
    p.mode = m1;
    const Image dvr = gl.render(p);
    p.mode = m2;
    const Image gm2d = gl.render(p);
    const double db = psnr(dvr, gm2d);
    EXPECT_GT(coverage(dvr), 0.05) << what;
    EXPECT_GE(db, 45.0) << what << " " << toString(m2) << ": max diff " << maxDifference(dvr, gm2d);
    std::printf("[ gm2d=dvr ] %-14s %-12s %6.2f dB (max diff %d)\n", what, toString(m2), db, maxDifference(dvr, gm2d));
  }
}

}  // namespace

TEST_F(GlTest, Gm2dPhantomMatchesReference) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction2D tf = boundaryTf2d(v);
  GlRaycaster gl(v, stats);
  gl.setTransferFunction2D(tf);
  for (render::RenderMode m : kGm2dModes) expectGm2dMatchesReference(v, tf, smallFrame(m, 21000), gl, stats.gradientMax, "phantom");
  for (render::RenderMode m : kGm2dModes) {
    render::RenderParams p = smallFrame(m, 21000);
    p.clip.enabled = true;
    p.clip.min = {0, 35, 0};
    p.clip.max = {75, 69, 69};
    p.clip.layer = 1.0;
    p.jitter = true;
    p.stepVoxels = 0.7;
    p.camera.azimuthDeg = -60;
    expectGm2dMatchesReference(v, tf, p, gl, stats.gradientMax, "phantom-clip");
  }
  // The gradient axis matters: the boundary widget changes the picture.
  const Image with = gl.render(smallFrame(render::RenderMode::Gm2d, 0));
  gl.setTransferFunction2D(io::fromTransferFunction1D(io::transferFunctionPreset("part-translucent"), v.info().minValue,
                                                      v.info().maxValue));
  EXPECT_GT(maxDifference(with, gl.render(smallFrame(render::RenderMode::Gm2d, 0))), 20);
}

TEST_F(GlTest, Gm2dSkippingDoesNotChangeTheImage) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats, 16);
  gl.setTransferFunction2D(boundaryTf2d(v));
  for (render::RenderMode m : kGm2dModes) {
    render::RenderParams p = smallFrame(m, 0);
    p.jitter = m == render::RenderMode::Gm2d;
    const Image on = gl.render(p);
    p.skipping = false;
    const Image off = gl.render(p);
    EXPECT_EQ(maxDifference(on, off), 0) << toString(m);
  }
  // Opaque only at high gradient magnitudes: skipping what activeBlocksGm leaves out changes nothing.
  io::TransferFunction2D edges;
  edges.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 96, {1, 1, 1, 0.3})};  // g > 5/8
  gl.setTransferFunction2D(edges);
  render::RenderParams p = smallFrame(render::RenderMode::Gm2dShaded, 0);
  const Image on = gl.render(p);
  EXPECT_GT(coverage(on), 0.05);
  p.skipping = false;
  EXPECT_EQ(maxDifference(on, gl.render(p)), 0);
}

// The engine (much air, large homogeneous parts): the 2D culling leaves out more blocks for a TF
// at high gradients only than for the whole canvas, and the image does not change.
TEST_F(GlTest, Gm2dCullingUsesTheGradientAxis) {
  if (!test::sharedDataPresent(kEngine)) GTEST_SKIP() << "no " << kEngine;
  const sparse::Volume v = engineVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats);
  io::TransferFunction2D all, edges;
  all.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 1, 1, 0.05})};
  edges.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 192, {1, 1, 1, 0.3})};  // g > 1/4
  gl.setTransferFunction2D(all);
  gl.render(smallFrame(render::RenderMode::Gm2d, 0));
  const auto allLeaves = gl.atlas().stats().activeLeaves;
  gl.setTransferFunction2D(edges);
  render::RenderParams p = smallFrame(render::RenderMode::Gm2d, 0);
  const Image on = gl.render(p);
  const auto edgeLeaves = gl.atlas().stats().activeLeaves;
  std::printf("[ culling ] engine gm2d active leaves: whole canvas %lld, g > 1/4 only %lld\n",
              static_cast<long long>(allLeaves), static_cast<long long>(edgeLeaves));
  EXPECT_LT(edgeLeaves, allLeaves);
  EXPECT_GT(coverage(on), 0.05);
  p.skipping = false;
  EXPECT_EQ(maxDifference(on, gl.render(p)), 0);
}

TEST_F(GlTest, Gm2dOfAConverted1dTfMatchesDvr) {
  const sparse::Volume v = phantomVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  GlRaycaster gl(v, stats);
  for (const char* preset : {"part", "part-translucent"}) {
    expectConvertedMatchesDvr(v, gl, io::transferFunctionPreset(preset), smallFrame(render::RenderMode::Dvr, 0), preset);
    render::RenderParams p = smallFrame(render::RenderMode::Dvr, 0);
    p.clip.enabled = true;
    p.clip.min = {0, 35, 0};
    p.clip.max = {75, 69, 69};
    p.clip.layer = 1.0;
    p.jitter = true;
    p.camera.azimuthDeg = -60;
    expectConvertedMatchesDvr(v, gl, io::transferFunctionPreset(preset), p, (std::string(preset) + "-clip").c_str());
  }
  if (test::sharedDataPresent(kEngine)) {
    const sparse::Volume e = engineVolume();
    GlRaycaster ge(e, sparse::computeLeafStats(e));
    expectConvertedMatchesDvr(e, ge, io::transferFunctionPreset("part-translucent"), smallFrame(render::RenderMode::Dvr, 0), "engine");
  }
}

TEST_F(GlTest, Gm2dEngineMatchesReference) {
  if (!test::sharedDataPresent(kEngine)) GTEST_SKIP() << "no " << kEngine;
  const sparse::Volume v = engineVolume();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const io::TransferFunction2D tf = boundaryTf2d(v);
  GlRaycaster gl(v, stats);
  gl.setTransferFunction2D(tf);
  for (render::RenderMode m : kGm2dModes) expectGm2dMatchesReference(v, tf, smallFrame(m, 100), gl, stats.gradientMax, "engine");
  render::RenderParams p = smallFrame(render::RenderMode::Gm2dShaded, 100);
  p.clip.enabled = true;
  p.clip.min = {0, 0, 0};
  p.clip.max = {255, 127, 127};
  p.clip.layer = 2.0;
  expectGm2dMatchesReference(v, tf, p, gl, stats.gradientMax, "engine-clip");
}

}  // namespace ctvdb::gpu
