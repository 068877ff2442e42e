// The GPU memory budget and the levels of detail (issue 7): the atlas never exceeds its budget;
// at a budget far too small for the active bricks the whole part still shows (its silhouette
// against the full-resolution render's), at coarser levels; at an ample budget the image equals
// the unbudgeted one. Skipped where no GL 4.5 context can be made.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "render/frame_geometry.h"
#include "gpu/gl_raycaster.h"
#include "gpu/gpu_memory.h"
#include "io/memory_source.h"
#include "io/transfer_function_1d.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lod_level.h"
#include "tests/gpu/gl_test_fixture.h"

namespace ctvdb::gpu {
namespace {

// A rounded block of material with a bore, smooth edges; 90 x 84 x 70 voxels (6 x 6 x 5 bricks of 16).
sparse::Volume part() {
  io::ScanInfo info;
  info.dims = {90, 84, 70};
  info.type = io::VoxelType::UInt16;
  info.spacing = {0.5, 0.5, 0.6};
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  for (int z = 0; z < 70; ++z)
    for (int y = 0; y < 84; ++y)
      for (int x = 0; x < 90; ++x) {
        const double dx = std::max(12.0 - x, x - 78.0), dy = std::max(10.0 - y, y - 72.0), dz = std::max(9.0 - z, z - 60.0);
        double d = std::max(dx, std::max(dy, dz));
        d = std::max(d, 9.0 - std::hypot(x - 45.0, y - 41.0));
        const double inside = 0.5 - 0.5 * std::tanh(d / 1.2);
        v[(static_cast<std::size_t>(z) * 84 + y) * 90 + x] = static_cast<std::uint16_t>(1500.0 + 40000.0 * inside);
      }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "budget-part");
  return sparse::ingest(source);
}

render::RenderParams frame(render::RenderMode mode) {
  render::RenderParams p;
  p.mode = mode;
  p.width = p.height = 96;
  p.isoValue = 20000;
  return p;
}

// Pixels the part covers (alpha of the frame over a transparent background).
std::vector<bool> silhouette(const Image& img) {
  std::vector<bool> s(img.rgba.size() / 4);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = img.rgba[i * 4 + 3] > 32;
  return s;
}

struct Scene {
  sparse::Volume volume = part();
  sparse::LeafStats stats = sparse::computeLeafStats(volume);
};
const Scene& scene() {
  static const Scene s;
  return s;
}

using AtlasBudgetTest = GlContextTest;

TEST_F(AtlasBudgetTest, TheDefaultBudgetIsTheDriversOrTheSetting) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  const render::GpuMemoryInfo& m = gl.gpuMemory();
  std::printf("[ budget ] driver free memory: %s (%s), default budget %lld MiB\n",
              m.freeBytes ? std::to_string(*m.freeBytes >> 20).c_str() : "unknown", m.source.c_str(),
              static_cast<long long>(gl.atlasBudget() >> 20));
  if (m.freeBytes) EXPECT_EQ(gl.atlasBudget(), *m.freeBytes / 4 * 3);
  else EXPECT_EQ(gl.atlasBudget(), render::kDefaultAtlasBudgetBytes);
}

TEST_F(AtlasBudgetTest, TooSmallABudgetStillShowsTheWholePartAtCoarserLevels) {
  const Scene& s = scene();
  for (render::RenderMode mode : {render::RenderMode::DvrShaded, render::RenderMode::Iso}) {
    SCOPED_TRACE(toString(mode));
    render::RenderParams p = frame(mode);
    p.background = {0, 0, 0, 0};
    GlRaycaster full(s.volume, s.stats, 16);
    full.setAtlasBudget(0);
    full.setTransferFunction(io::transferFunctionPreset("part"));
    const Image reference = full.render(p);
    const std::int64_t activeBricks = full.atlas().stats().activeBricks;
    ASSERT_GT(activeBricks, 40);
    const std::int64_t slot = full.atlas().stats().slotBytes;
    const std::vector<bool> want = silhouette(reference);
    const std::size_t covered = std::count(want.begin(), want.end(), true);
    ASSERT_GT(covered, want.size() / 10);
    for (std::int64_t slots : {std::int64_t(1), std::int64_t(3), activeBricks / 4, activeBricks - 1}) {
      GlRaycaster gl(s.volume, s.stats, 16);
      // The budget covers everything on the GPU: the fixed textures, and so many atlas slots.
      gl.setAtlasBudget(gl.memoryStats().fixed() + slots * slot + slot / 2);
      gl.setTransferFunction(io::transferFunctionPreset("part"));
      const Image img = gl.render(p);
      const auto& st = gl.atlas().stats();
      EXPECT_LE(st.atlasBytes, slots * slot + slot / 2) << slots;
      EXPECT_LE(gl.memoryStats().total(), gl.atlasBudget()) << slots;
      EXPECT_GT(st.coarsestLevel(), 0) << slots;
      EXPECT_EQ(std::accumulate(st.bricksAtLevel.begin(), st.bricksAtLevel.end(), std::int64_t(0)), st.activeBricks);
      const std::vector<bool> got = silhouette(img);
      std::size_t both = 0, extra = 0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        both += got[i] && want[i];
        extra += got[i] && !want[i];
      }
      std::printf("[ lod ] %-10s %3lld slots: levels %d..%d, silhouette %.3f kept, %.3f extra\n", toString(mode),
                  static_cast<long long>(slots), st.finestLevel(), st.coarsestLevel(), double(both) / covered,
                  double(extra) / covered);
      // At 8x per axis (one brick for the whole part) the edges and corners of the iso surface
      // round off by up to a coarse voxel: most, not all, of the silhouette stays.
      EXPECT_GE(double(both) / covered, st.coarsestLevel() >= 3 ? 0.85 : 0.95) << slots;
      EXPECT_LE(double(extra) / covered, 0.1) << slots;
    }
  }
}

TEST_F(AtlasBudgetTest, TheAtlasNeverExceedsTheBudgetAcrossTransferFunctionsAndClips) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  const std::int64_t slot = gl.atlas().stats().slotBytes > 0 ? gl.atlas().stats().slotBytes : 20 * 20 * 20 * 2;
  const char* presets[] = {"part", "dense", "part-translucent"};
  int k = 0;
  const std::int64_t fixed = gl.memoryStats().fixed();
  for (std::int64_t slots : {2, 7, 30, 90, 400}) {
    gl.setAtlasBudget(fixed + slots * slot);
    for (const char* preset : presets) {
      gl.setTransferFunction(io::transferFunctionPreset(preset));
      render::RenderParams p = frame(render::RenderMode::Dvr);
      p.width = p.height = 24;
      if (++k % 2) {
        p.clip.enabled = true;
        p.clip.min = {0, 0, 0};
        p.clip.max = {89, 40, 69};
      }
      gl.render(p);
      const auto& st = gl.atlas().stats();
      EXPECT_LE(st.atlasBytes, slots * slot) << slots << " " << preset;
      EXPECT_LE(st.residentBricks * slot, slots * slot);
      EXPECT_LE(gl.memoryStats().total(), gl.atlasBudget());
      EXPECT_EQ(std::accumulate(st.bricksAtLevel.begin(), st.bricksAtLevel.end(), std::int64_t(0)), st.activeBricks);
    }
  }
}

TEST_F(AtlasBudgetTest, AnAmpleBudgetGivesTheUnbudgetedImage) {
  const Scene& s = scene();
  GlRaycaster none(s.volume, s.stats, 16), ample(s.volume, s.stats, 16);
  none.setAtlasBudget(0);
  for (GlRaycaster* gl : {&none, &ample}) gl->setTransferFunction(io::transferFunctionPreset("part-translucent"));
  for (render::RenderMode m : {render::RenderMode::DvrShaded, render::RenderMode::Iso, render::RenderMode::GmModulated}) {
    render::RenderParams p = frame(m);
    p.width = p.height = 64;
    none.render(p);
    ample.setAtlasBudget(ample.memoryStats().fixed() + none.atlas().stats().activeBricks * none.atlas().stats().slotBytes);
    const Image a = none.render(p), b = ample.render(p);
    EXPECT_EQ(maxDifference(a, b), 0) << toString(m);
    EXPECT_EQ(ample.atlas().stats().coarsestLevel(), 0);
    EXPECT_LE(ample.memoryStats().total(), ample.atlasBudget());
  }
}

// The clip box limits the bricks: a thin slab needs fewer than the whole part, and the image in
// the box matches the CPU reference.
TEST_F(AtlasBudgetTest, TheClipBoxChoosesTheBricks) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  render::RenderParams p = frame(render::RenderMode::DvrShaded);
  gl.render(p);
  const std::int64_t whole = gl.atlas().stats().activeBricks;
  p.clip.enabled = true;
  p.clip.min = {0, 0, 20};
  p.clip.max = {89, 83, 30};
  const Image clipped = gl.render(p);
  const std::int64_t slab = gl.atlas().stats().activeBricks;
  EXPECT_LT(slab, whole / 2);
  const Image reference = renderReference(s.volume, io::transferFunctionPreset("part"), s.stats.gradientMax, p);
  EXPECT_GE(psnr(clipped, reference), 40.0);
}

// Frustum culling (bricks chosen by visibility): cameras that see part of the scan.
render::RenderParams zoomed(render::RenderMode mode, double azimuth) {
  render::RenderParams p = frame(mode);
  p.camera.azimuthDeg = azimuth;
  p.camera.distance = 0.55;
  p.camera.fovYDeg = 28;
  p.camera.target = {18, -10, 6};
  return p;
}

std::size_t coveredPixels(const Image& img) {
  const auto s = silhouette(img);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), true));
}

TEST(ViewFrustum, BoxesBehindBesideAndInFront) {
  io::ScanInfo scan;
  scan.dims = {100, 100, 100};
  render::RenderParams p;
  p.camera.azimuthDeg = 0;
  p.camera.elevationDeg = 0;
  p.camera.fovYDeg = 30;
  const render::FrameGeometry g = render::frameGeometry(scan, p);  // eye on +X, looking along -X at the centre
  const render::Frustum f = render::viewFrustum(g);
  const render::Vec3 c{49.5, 49.5, 49.5};
  EXPECT_FALSE(f.outside({c[0] - 1, c[1] - 1, c[2] - 1}, {c[0] + 1, c[1] + 1, c[2] + 1}));
  // Behind the eye, and far beside the view axis (30 degrees: the half width at the centre is
  // about 0.27 of the distance).
  EXPECT_TRUE(f.outside({g.eye[0] + 1, c[1] - 1, c[2] - 1}, {g.eye[0] + 3, c[1] + 1, c[2] + 1}));
  const double r = g.eye[0] - c[0];
  EXPECT_TRUE(f.outside({c[0] - 1, c[1] + 0.4 * r, c[2] - 1}, {c[0] + 1, c[1] + 0.4 * r + 2, c[2] + 1}));
  EXPECT_TRUE(f.outside({c[0] - 1, c[1] - 1, c[2] - 0.4 * r - 2}, {c[0] + 1, c[1] + 1, c[2] - 0.4 * r}));
  EXPECT_FALSE(f.outside({c[0] - 1, c[1] + 0.2 * r, c[2] - 1}, {c[0] + 1, c[1] + 0.2 * r + 2, c[2] + 1}));
  // A box straddling a side plane is inside; every pixel's ray lies inside the frustum.
  EXPECT_FALSE(f.outside({c[0] - 1, c[1] + 0.2 * r, c[2] - 1}, {c[0] + 1, c[1] + 0.4 * r, c[2] + 1}));
  for (int y : {0, g.height - 1})
    for (int x : {0, g.width - 1}) {
      const render::Vec3 d = g.rayDirection(x, y);
      for (const auto& pl : f.planes) EXPECT_GE(pl[0] * d[0] + pl[1] * d[1] + pl[2] * d[2], 0.0);
    }
  // Index space: the same answer for a box given in voxels.
  scan.spacing = {0.5, 0.5, 2.0};
  scan.origin = {3, -4, 10};
  const render::FrameGeometry g2 = render::frameGeometry(scan, p);
  const render::Frustum world = render::viewFrustum(g2), index = world.toIndexSpace(scan.origin, scan.spacing);
  for (const render::Vec3& lo : {render::Vec3{0, 0, 0}, render::Vec3{40, 90, 40}, render::Vec3{45, 45, 45}, render::Vec3{0, 95, 95}}) {
    const render::Vec3 hi{lo[0] + 4, lo[1] + 4, lo[2] + 4};
    render::Vec3 wlo, whi;
    for (int a = 0; a < 3; ++a) {
      wlo[a] = scan.origin[a] + scan.spacing[a] * lo[a];
      whi[a] = scan.origin[a] + scan.spacing[a] * hi[a];
    }
    EXPECT_EQ(index.outside(lo, hi), world.outside(wlo, whi));
  }
}

// At an ample budget the culled frame is the unculled frame, for cameras that cull many bricks,
// one inside the scan's box among them.
TEST_F(AtlasBudgetTest, FrustumCullingLeavesTheImageUnchanged) {
  const Scene& s = scene();
  GlRaycaster culled(s.volume, s.stats, 16), all(s.volume, s.stats, 16);
  all.setFrustumCulling(false);
  for (GlRaycaster* gl : {&culled, &all}) {
    gl->setAtlasBudget(0);
    gl->setTransferFunction(io::transferFunctionPreset("part-translucent"));
  }
  render::RenderParams inside = zoomed(render::RenderMode::DvrShaded, 200);
  inside.camera.distance = 0.2;  // the eye in the scan's box: bricks behind it are culled
  std::int64_t culledSome = 0;
  for (const render::RenderParams& base : {frame(render::RenderMode::DvrShaded), zoomed(render::RenderMode::DvrShaded, 35),
                                   zoomed(render::RenderMode::DvrShaded, 130), inside}) {
    for (render::RenderMode m : {render::RenderMode::DvrShaded, render::RenderMode::Iso, render::RenderMode::Dvr}) {
      render::RenderParams p = base;
      p.mode = m;
      p.width = p.height = 64;
      const Image a = culled.render(p), b = all.render(p);
      EXPECT_EQ(maxDifference(a, b), 0) << toString(m) << " azimuth " << p.camera.azimuthDeg;
      EXPECT_GT(coveredPixels(b), 0u);
      EXPECT_EQ(all.atlas().stats().culledBricks, 0);
      EXPECT_EQ(culled.atlas().stats().activeBricks + culled.atlas().stats().culledBricks,
                all.atlas().stats().activeBricks);
      culledSome = std::max(culledSome, culled.atlas().stats().culledBricks);
    }
  }
  std::printf("[ frustum ] up to %lld of %lld active bricks culled\n", static_cast<long long>(culledSome),
              static_cast<long long>(all.atlas().stats().activeBricks));
  EXPECT_GT(culledSome, all.atlas().stats().activeBricks / 3);
}

// A small budget: the zoomed-in view counts only the bricks it sees, so it shows more of them at
// level 0 than the whole view does; orbiting brings culled bricks into view, which are chosen
// again (the frame covers what the unbudgeted frame covers: no blank).
TEST_F(AtlasBudgetTest, AZoomedInViewShowsFinerLevelsAndOrbitingChoosesAgain) {
  const Scene& s = scene();
  GlRaycaster full(s.volume, s.stats, 16);
  full.setAtlasBudget(0);
  full.setTransferFunction(io::transferFunctionPreset("part"));
  full.render(frame(render::RenderMode::DvrShaded));
  const std::int64_t activeBricks = full.atlas().stats().activeBricks;
  const std::int64_t slot = full.atlas().stats().slotBytes;
  GlRaycaster gl(s.volume, s.stats, 16);
  const std::int64_t budget = gl.memoryStats().fixed() + (activeBricks / 3) * slot;
  gl.setAtlasBudget(budget);
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  gl.render(frame(render::RenderMode::DvrShaded));
  const std::int64_t wholeLevel0 = gl.atlas().stats().bricksAtLevel[0];
  EXPECT_GT(gl.atlas().stats().coarsestLevel(), 0);
  EXPECT_LE(gl.memoryStats().total(), budget);
  for (double azimuth : {35.0, 80.0, 125.0, 170.0, 215.0, 260.0, 305.0}) {
    const render::RenderParams p = zoomed(render::RenderMode::DvrShaded, azimuth);
    const Image img = gl.render(p);
    const auto& st = gl.atlas().stats();
    const Image ref = full.render(p);
    std::printf("[ frustum ] azimuth %3.0f: %lld bricks in view of %lld, %lld at level 0 (whole view %lld), "
                "%lld uploaded, PSNR %.1f dB\n",
                azimuth, static_cast<long long>(st.activeBricks), static_cast<long long>(activeBricks),
                static_cast<long long>(st.bricksAtLevel[0]), static_cast<long long>(wholeLevel0),
                static_cast<long long>(st.uploadedBricks), psnr(img, ref));
    EXPECT_LT(st.activeBricks, activeBricks) << azimuth;
    EXPECT_GT(st.bricksAtLevel[0], wholeLevel0) << azimuth;
    EXPECT_LE(gl.memoryStats().total(), budget) << azimuth;
    // No blank: the part's silhouette is the unbudgeted one's.
    const auto want = silhouette(ref), got = silhouette(img);
    std::size_t both = 0, covered = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      covered += want[i];
      both += want[i] && got[i];
    }
    ASSERT_GT(covered, want.size() / 10) << azimuth;
    EXPECT_GE(double(both) / covered, 0.97) << azimuth;
    EXPECT_GE(psnr(img, ref), 20.0) << azimuth;
  }
}

// At an ample budget an orbit uploads every brick once: culled bricks are not uploaded until
// they come into view, and none is evicted for them.
TEST_F(AtlasBudgetTest, AnOrbitAtAnAmpleBudgetUploadsEachBrickOnce) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  gl.atlas().allowIdentityLayout(false);  // the paged policy: this small scene would be laid out whole
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  std::int64_t uploads = 0, firstView = 0, active = 0;
  for (double azimuth = 35; azimuth < 395; azimuth += 40) {
    render::RenderParams p = zoomed(render::RenderMode::Dvr, azimuth);
    p.width = p.height = 32;
    gl.render(p);
    const auto& st = gl.atlas().stats();
    uploads += st.uploadedBricks;
    if (azimuth == 35) firstView = st.uploadedBricks;
    active = st.activeBricks + st.culledBricks;
    EXPECT_GT(st.culledBricks, 0) << azimuth;
    EXPECT_EQ(st.residentBricks, std::min<std::int64_t>(uploads, active)) << azimuth;
  }
  std::printf("[ frustum ] orbit: %lld uploads for %lld active bricks (%lld in the first view)\n",
              static_cast<long long>(uploads), static_cast<long long>(active), static_cast<long long>(firstView));
  EXPECT_LT(firstView, active);
  EXPECT_GT(uploads, firstView);
  EXPECT_LE(uploads, active);
}

}  // namespace
}  // namespace ctvdb::gpu
