// The GPU memory budget and the levels of detail (issue 7): the atlas never exceeds its budget;
// at a budget far too small for the active bricks the whole part still shows (its silhouette
// against the full-resolution render's), at coarser levels; at an ample budget the image equals
// the unbudgeted one. Skipped where no GL 4.5 context can be made.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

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

RenderParams frame(RenderMode mode) {
  RenderParams p;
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
  const GpuMemoryInfo& m = gl.gpuMemory();
  std::printf("[ budget ] driver free memory: %s (%s), default budget %lld MiB\n",
              m.freeBytes ? std::to_string(*m.freeBytes >> 20).c_str() : "unknown", m.source.c_str(),
              static_cast<long long>(gl.atlasBudget() >> 20));
  if (m.freeBytes) EXPECT_EQ(gl.atlasBudget(), *m.freeBytes / 4 * 3);
  else EXPECT_EQ(gl.atlasBudget(), kDefaultAtlasBudgetBytes);
}

TEST_F(AtlasBudgetTest, TooSmallABudgetStillShowsTheWholePartAtCoarserLevels) {
  const Scene& s = scene();
  for (RenderMode mode : {RenderMode::DvrShaded, RenderMode::Iso}) {
    SCOPED_TRACE(toString(mode));
    RenderParams p = frame(mode);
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
      gl.setAtlasBudget(slots * slot + slot / 2);
      gl.setTransferFunction(io::transferFunctionPreset("part"));
      const Image img = gl.render(p);
      const auto& st = gl.atlas().stats();
      EXPECT_LE(st.atlasBytes, gl.atlasBudget()) << slots;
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
  for (std::int64_t slots : {2, 7, 30, 90, 400}) {
    gl.setAtlasBudget(slots * slot);
    for (const char* preset : presets) {
      gl.setTransferFunction(io::transferFunctionPreset(preset));
      RenderParams p = frame(RenderMode::Dvr);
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
      EXPECT_EQ(std::accumulate(st.bricksAtLevel.begin(), st.bricksAtLevel.end(), std::int64_t(0)), st.activeBricks);
    }
  }
}

TEST_F(AtlasBudgetTest, AnAmpleBudgetGivesTheUnbudgetedImage) {
  const Scene& s = scene();
  GlRaycaster none(s.volume, s.stats, 16), ample(s.volume, s.stats, 16);
  none.setAtlasBudget(0);
  for (GlRaycaster* gl : {&none, &ample}) gl->setTransferFunction(io::transferFunctionPreset("part-translucent"));
  for (RenderMode m : {RenderMode::DvrShaded, RenderMode::Iso, RenderMode::GmModulated}) {
    RenderParams p = frame(m);
    p.width = p.height = 64;
    none.render(p);
    ample.setAtlasBudget(none.atlas().stats().activeBricks * none.atlas().stats().slotBytes);
    const Image a = none.render(p), b = ample.render(p);
    EXPECT_EQ(maxDifference(a, b), 0) << toString(m);
    EXPECT_EQ(ample.atlas().stats().coarsestLevel(), 0);
    EXPECT_LE(ample.atlas().stats().atlasBytes, ample.atlasBudget());
  }
}

// The clip box limits the bricks: a thin slab needs fewer than the whole part, and the image in
// the box matches the CPU reference.
TEST_F(AtlasBudgetTest, TheClipBoxChoosesTheBricks) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  RenderParams p = frame(RenderMode::DvrShaded);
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

}  // namespace
}  // namespace ctvdb::gpu
