// The lh / fs modes' aux textures inside the GPU budget (issue 7): coarser levels of the LH pair
// (mean) and the size bins (largest pore bin), the LH pair in RG16, the per-leaf ranges a coarse
// level gives the culling; and the GL raycaster: at an ample budget the same image, at budgets
// that force a coarser aux texture a non-blank image close to the full one (PSNR printed), the
// GPU total within the budget. The GL tests skip where no GL 4.5 context can be made.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "gpu/aux_levels.h"
#include "gpu/gl_raycaster.h"
#include "io/memory_source.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/lod_level.h"
#include "sparse/pore_defaults.h"
#include "tests/gpu/gl_test_fixture.h"

namespace ctvdb::gpu {
namespace {

LhPairVolume rampPair(std::array<std::int64_t, 3> d) {
  LhPairVolume v;
  v.dims = d;
  for (std::int64_t z = 0; z < d[2]; ++z)
    for (std::int64_t y = 0; y < d[1]; ++y)
      for (std::int64_t x = 0; x < d[0]; ++x) {
        v.values.push_back(static_cast<float>(x + 10 * y + 100 * z));
        v.values.push_back(static_cast<float>(std::sin(0.7 * x + 1.3 * y + 0.4 * z) * 50.0));
      }
  return v;
}

TEST(AuxLevels, TheLhPairIsTheMeanOfEachComponent) {
  const LhPairVolume fine = rampPair({5, 4, 3});
  const LhPairVolume coarse = downsampleLhPair(fine);
  EXPECT_EQ(coarse.dims, (std::array<std::int64_t, 3>{3, 2, 2}));
  ASSERT_EQ(coarse.values.size(), 3u * 2 * 2 * 2);
  const auto at = [&](const LhPairVolume& v, std::int64_t x, std::int64_t y, std::int64_t z, int c) {
    return v.values[2 * static_cast<std::size_t>((z * v.dims[1] + y) * v.dims[0] + x) + c];
  };
  for (std::int64_t z = 0; z < 2; ++z)
    for (std::int64_t y = 0; y < 2; ++y)
      for (std::int64_t x = 0; x < 3; ++x)
        for (int c = 0; c < 2; ++c) {
          double sum = 0;
          int n = 0;
          for (std::int64_t fz = 2 * z; fz < std::min<std::int64_t>(2 * z + 2, 3); ++fz)
            for (std::int64_t fy = 2 * y; fy < 2 * y + 2; ++fy)
              for (std::int64_t fx = 2 * x; fx < std::min<std::int64_t>(2 * x + 2, 5); ++fx, ++n) sum += at(fine, fx, fy, fz, c);
          EXPECT_NEAR(at(coarse, x, y, z, c), sum / n, 1e-4) << x << y << z << c;
        }
  EXPECT_EQ(sparse::lodDims(fine.dims, 1), coarse.dims);
}

TEST(AuxLevels, SizeBinsKeepEveryPore) {
  SizeBinVolume fine;
  fine.dims = {7, 6, 5};
  fine.bins.assign(7 * 6 * 5, 0);
  const auto idx = [&](int x, int y, int z) { return static_cast<std::size_t>((z * 6 + y) * 7 + x); };
  fine.bins[idx(1, 1, 1)] = 12;   // a one-voxel pore beside a larger one in the same coarse voxel
  fine.bins[idx(0, 0, 0)] = 40;
  fine.bins[idx(6, 5, 4)] = 3;    // in a partial coarse voxel at the far corner
  fine.bins[idx(2, 2, 2)] = 255;  // too big, beside a pore: the pore wins
  fine.bins[idx(3, 3, 2)] = 7;
  fine.bins[idx(4, 0, 0)] = 255;  // too big alone
  SizeBinVolume c = downsampleSizeBins(fine);
  ASSERT_EQ(c.dims, (std::array<std::int64_t, 3>{4, 3, 3}));
  const auto cidx = [&](int x, int y, int z) { return static_cast<std::size_t>((z * 3 + y) * 4 + x); };
  EXPECT_EQ(c.bins[cidx(0, 0, 0)], 40);
  EXPECT_EQ(c.bins[cidx(3, 2, 2)], 3);
  EXPECT_EQ(c.bins[cidx(1, 1, 1)], 7);
  EXPECT_EQ(c.bins[cidx(2, 0, 0)], 255);
  EXPECT_EQ(c.bins[cidx(1, 0, 0)], 0);
  // Every fine pore voxel's coarse voxel (v >> 1, as the shader reads it) holds a pore bin at least as large.
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 7; ++x) {
        const int b = fine.bins[idx(x, y, z)];
        if (b >= 1 && b <= 254) {
          const int cb = c.bins[cidx(x >> 1, y >> 1, z >> 1)];
          EXPECT_TRUE(cb >= b && cb <= 254) << x << y << z;
        }
      }
  // Down to one voxel: the largest pore of all.
  for (int l = 0; l < 3; ++l) c = downsampleSizeBins(c);
  EXPECT_EQ(c.dims, (std::array<std::int64_t, 3>{1, 1, 1}));
  EXPECT_EQ(c.bins[0], 40);
}

TEST(AuxLevels, Rg16QuantizationStaysWithinItsBound) {
  const LhPairVolume v = rampPair({9, 8, 7});
  const auto [mn, mx] = std::minmax_element(v.values.begin(), v.values.end());
  const double vmin = *mn, vmax = *mx;
  const std::vector<std::uint16_t> q = quantizeLhPair(v, vmin, vmax);
  ASSERT_EQ(q.size(), v.values.size());
  const double bound = lhQuantizationError(vmin, vmax);
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    worst = std::max(worst, std::abs(vmin + q[i] / 65535.0 * (vmax - vmin) - v.values[i]));
  EXPECT_LE(worst, bound * (1 + 1e-6));
  EXPECT_GT(worst, bound / 4);  // the bound is tight, not loose by orders
  EXPECT_EQ(q[std::distance(v.values.begin(), mn)], 0);
  EXPECT_EQ(q[std::distance(v.values.begin(), mx)], 65535);
}

// The ranges of a coarse level hold every coarse value a sample in the leaf reads.
TEST(AuxLevels, LeafRangesOfACoarseLevelHoldWhatItsSamplesRead) {
  const std::array<std::int64_t, 3> dims{37, 21, 18};
  const LhPairVolume fine = rampPair(dims);
  const LhLeafRanges r0 = lhLeafRangesAtLevel(fine, 0, dims), direct = lhLeafRanges(fine);
  EXPECT_EQ(r0.firstMin, direct.firstMin);
  EXPECT_EQ(r0.secondMax, direct.secondMax);
  LhPairVolume coarse = fine;
  for (int level = 1; level <= 4; ++level) {
    coarse = downsampleLhPair(coarse);
    const LhLeafRanges r = lhLeafRangesAtLevel(coarse, level, dims);
    ASSERT_EQ(r.leaves, direct.leaves);
    const double s = std::ldexp(1.0, -level);
    // Sample positions across the scan; the trilinear lookup's texels at (p + 0.5) * s - 0.5.
    for (double z = -0.5; z <= dims[2] - 0.5; z += 0.37)
      for (double y = -0.5; y <= dims[1] - 0.5; y += 0.61)
        for (double x = -0.5; x <= dims[0] - 0.5; x += 0.53) {
          const double p[3] = {x, y, z};
          std::int64_t leaf[3], c0[3];
          for (int a = 0; a < 3; ++a) {
            leaf[a] = static_cast<std::int64_t>(std::floor(std::clamp(p[a], 0.0, double(dims[a] - 1)))) >> 3;
            c0[a] = static_cast<std::int64_t>(std::floor((p[a] + 0.5) * s - 0.5));
          }
          const std::size_t li = static_cast<std::size_t>((leaf[2] * r.leaves[1] + leaf[1]) * r.leaves[0] + leaf[0]);
          for (int k = 0; k < 8; ++k) {
            std::int64_t c[3];
            for (int a = 0; a < 3; ++a) c[a] = std::clamp<std::int64_t>(c0[a] + ((k >> a) & 1), 0, coarse.dims[a] - 1);
            const std::size_t ci = static_cast<std::size_t>((c[2] * coarse.dims[1] + c[1]) * coarse.dims[0] + c[0]);
            ASSERT_GE(coarse.values[2 * ci], r.firstMin[li]) << level;
            ASSERT_LE(coarse.values[2 * ci], r.firstMax[li]) << level;
            ASSERT_GE(coarse.values[2 * ci + 1], r.secondMin[li]) << level;
            ASSERT_LE(coarse.values[2 * ci + 1], r.secondMax[li]) << level;
          }
        }
  }
}

// A block of material in air with spherical pores (as lh_fs_render_test's phantom, smaller).
sparse::Volume porousPart() {
  io::ScanInfo info;
  info.dims = {52, 48, 40};
  info.type = io::VoxelType::UInt16;
  info.spacing = {0.5, 0.5, 0.6};
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  const double pores[3][4] = {{20, 22, 18, 4.5}, {33, 28, 16, 3}, {18, 32, 26, 3.5}};
  for (int z = 0; z < 40; ++z)
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 52; ++x) {
        const double dx = std::max(7.0 - x, x - 44.0), dy = std::max(7.0 - y, y - 40.0), dz = std::max(6.0 - z, z - 34.0);
        double d = std::max(dx, std::max(dy, dz));
        for (const auto& p : pores)
          d = std::max(d, p[3] - std::sqrt((x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2])));
        const double inside = 0.5 - 0.5 * std::tanh(d / 1.2);
        v[(static_cast<std::size_t>(z) * 48 + y) * 52 + x] = static_cast<std::uint16_t>(2000.0 + 38000.0 * inside);
      }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "aux-budget-part");
  return sparse::ingest(source);
}

struct Scene {
  sparse::Volume volume;
  sparse::LeafStats stats;
  LhPairVolume lh;
  SizeBinVolume bins;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene r{porousPart(), {}, {}, {}};
    r.stats = sparse::computeLeafStats(r.volume);
    const sparse::Histograms h = sparse::computeHistograms(r.volume, r.stats.gradientMax);
    r.lh = denseLhPair(sparse::computeLh(r.volume, sparse::LhOptions{}, nullptr, &h));
    const sparse::PoreSettings ps = sparse::derivePoreSettings(h, r.volume.scan().voxelCount());
    r.bins = denseSizeBins(sparse::computeFeatureSize(r.volume, r.stats, ps.features));
    return r;
  }();
  return s;
}

io::TransferFunction2D lhTf() {  // the material side of a boundary red, the air side blue
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Gauss, 150, 150, 200, 200, {1.0, 0.3, 0.2, 0.6}),
                io::Widget::make(io::WidgetKind::Gauss, -90, -90, 200, 200, {0.2, 0.4, 1.0, 0.4})};
  return tf;
}

io::TransferFunction2D poresRed() {  // every pore red, whatever its size and density
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 0, 0, 0.6})};
  return tf;
}

render::RenderParams frame(render::RenderMode mode) {
  render::RenderParams p;
  p.mode = mode;
  p.width = p.height = 80;
  return p;
}

std::size_t colouredPixels(const Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += img.rgba[i] || img.rgba[i + 1] || img.rgba[i + 2];
  return n;
}

using AuxBudgetTest = GlContextTest;

// Bytes of the aux texture at (level, bytes a voxel).
std::int64_t auxBytes(const std::array<std::int64_t, 3>& dims, int level, int perVoxel) {
  const auto d = sparse::lodDims(dims, level);
  return d[0] * d[1] * d[2] * perVoxel;
}

// A budget whose room (after the fixed textures) fits `aux` in its half but not `finer` (the next
// finer choice; 0: none), and leaves the atlas `atlasRoom` where that allows.
std::int64_t budgetFor(GlRaycaster& gl, std::int64_t atlasRoom, std::int64_t aux, std::int64_t finer) {
  std::int64_t room = std::max(atlasRoom, aux) + aux;
  if (finer > 0) room = std::min(room, 2 * finer - 2);
  return gl.memoryStats().fixed() + room;
}

TEST_F(AuxBudgetTest, LhAtAmpleAndSmallerBudgets) {
  const Scene& s = scene();
  const auto& dims = s.volume.scan().dims;
  GlRaycaster full(s.volume, s.stats, 16);
  full.setAtlasBudget(0);
  full.setLhVolume(s.lh);
  full.setTransferFunction2D(lhTf());
  for (render::RenderMode m : {render::RenderMode::Lh, render::RenderMode::LhShaded}) {
    SCOPED_TRACE(toString(m));
    const Image reference = full.render(frame(m));
    ASSERT_EQ(full.auxTexture().format, AuxFormat::RG32F);
    ASSERT_EQ(full.auxTexture().level, 0);
    const std::size_t covered = colouredPixels(reference);
    ASSERT_GT(covered, reference.rgba.size() / 4 / 20);
    const std::int64_t atlasRoom = (full.atlas().stats().activeBricks + 2) * full.atlas().stats().slotBytes;
    struct Case {
      int level;
      const char* format;
      double minPsnr;
    };
    // Ample (the full pair fits), RG16 at full resolution, RG16 at levels 1 and 2.
    // Last: the full pair with less than half the room, as every brick of this scan needs less
    // than the other half (36 bricks of 16^3).
    for (const Case& c : {Case{0, "RG32F", INFINITY}, Case{0, "RG16", 60.0}, Case{1, "RG16", 20.0}, Case{2, "RG16", 13.0},
                          Case{-1, "RG32F", INFINITY}}) {
      GlRaycaster gl(s.volume, s.stats, 16);
      const bool rg32 = std::string(c.format) == "RG32F";
      const std::int64_t aux = auxBytes(dims, std::max(c.level, 0), rg32 ? 8 : 4);
      const std::int64_t finer = rg32 ? 0 : c.level == 0 ? auxBytes(dims, 0, 8) : auxBytes(dims, c.level - 1, 4);
      const std::int64_t budget =
          c.level < 0 ? gl.memoryStats().fixed() + aux + 9 * atlasRoom / 8 : budgetFor(gl, atlasRoom, aux, finer);
      if (c.level < 0) { ASSERT_GT(aux, (budget - gl.memoryStats().fixed()) / 2); }  // more than half the room
      // Where the aux texture's half is that small, the atlas's is too: it goes coarser as well.
      const bool atlasAmple = budget - gl.memoryStats().fixed() - aux >= atlasRoom;
      gl.setAtlasBudget(budget);
      gl.setLhVolume(s.lh);
      gl.setTransferFunction2D(lhTf());
      const Image img = gl.render(frame(m));
      const AuxTextureInfo& t = gl.auxTexture();
      const GpuMemoryStats mem = gl.memoryStats();
      const double db = psnr(img, reference);
      std::printf("[ aux ] %-9s %-5s level %d: %lld bytes, GPU total %lld of %lld, atlas levels %d..%d, PSNR %.2f dB, "
                  "max diff %d, %zu of %zu px coloured\n",
                  toString(m), toString(t.format), t.level, static_cast<long long>(t.bytes),
                  static_cast<long long>(mem.total()), static_cast<long long>(budget), gl.atlas().stats().finestLevel(),
                  gl.atlas().stats().coarsestLevel(), db, maxDifference(img, reference), colouredPixels(img), covered);
      EXPECT_EQ(t.kind, AuxKind::LhPair);
      EXPECT_EQ(t.level, std::max(c.level, 0));
      EXPECT_STREQ(toString(t.format), c.format);
      EXPECT_EQ(t.bytes, aux);
      EXPECT_EQ(mem.aux, aux);
      EXPECT_LE(mem.total(), budget);
      if (atlasAmple) { EXPECT_EQ(gl.atlas().stats().coarsestLevel(), 0); }  // the atlas kept its room
      if (std::isinf(c.minPsnr)) {
        EXPECT_EQ(maxDifference(img, reference), 0);
      } else {
        EXPECT_GE(db, c.minPsnr);
        EXPECT_GT(colouredPixels(img), covered / 2);  // not blank
      }
    }
  }
}

// fs: the size bins at coarser levels keep every pore (the red pores cover at least the pixels
// they cover at full resolution), and the total stays in the budget.
TEST_F(AuxBudgetTest, FsAtCoarserLevelsKeepsEveryPore) {
  const Scene& s = scene();
  const auto& dims = s.volume.scan().dims;
  GlRaycaster full(s.volume, s.stats, 16);
  full.setAtlasBudget(0);
  full.setFeatureSize(s.bins);
  full.setTransferFunction(io::TransferFunction1D{});
  full.setTransferFunction2D(poresRed());
  const Image reference = full.render(frame(render::RenderMode::Fs));
  const std::size_t covered = colouredPixels(reference);
  ASSERT_GT(covered, 20u);
  const std::int64_t atlasRoom = (full.atlas().stats().activeBricks + 2) * full.atlas().stats().slotBytes;
  for (int level : {0, 1, 2}) {
    GlRaycaster gl(s.volume, s.stats, 16);
    const std::int64_t aux = auxBytes(dims, level, 1);
    const std::int64_t budget = budgetFor(gl, atlasRoom, aux, level ? auxBytes(dims, level - 1, 1) : 0);
    gl.setAtlasBudget(budget);
    gl.setFeatureSize(s.bins);
    gl.setTransferFunction(io::TransferFunction1D{});
    gl.setTransferFunction2D(poresRed());
    const Image img = gl.render(frame(render::RenderMode::Fs));
    EXPECT_EQ(gl.auxTexture().kind, AuxKind::SizeBins);
    EXPECT_EQ(gl.auxTexture().level, level);
    EXPECT_LE(gl.memoryStats().total(), budget);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
      const bool want = reference.rgba[i] || reference.rgba[i + 1] || reference.rgba[i + 2];
      kept += want && img.rgba[i] > 0;
    }
    std::printf("[ aux ] fs level %d: %lld bytes, pores cover %zu px (full %zu, %zu of them kept), PSNR %.2f dB\n", level,
                static_cast<long long>(gl.auxTexture().bytes), colouredPixels(img), covered, kept, psnr(img, reference));
    if (level == 0) { EXPECT_EQ(maxDifference(img, reference), 0); }
    EXPECT_EQ(kept, covered) << level;
    EXPECT_GE(colouredPixels(img), covered);
  }
}

// Switching modes: only the frame's aux texture is on the GPU, and the atlas gets its room back.
TEST_F(AuxBudgetTest, OnlyTheModesAuxTextureIsOnTheGpu) {
  const Scene& s = scene();
  GlRaycaster gl(s.volume, s.stats, 16);
  gl.setLhVolume(s.lh);
  gl.setFeatureSize(s.bins);
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  gl.setTransferFunction2D(lhTf());
  gl.render(frame(render::RenderMode::Lh));
  EXPECT_EQ(gl.auxTexture().kind, AuxKind::LhPair);
  EXPECT_EQ(gl.memoryStats().aux, s.volume.scan().voxelCount() * 8);
  gl.render(frame(render::RenderMode::Fs));
  EXPECT_EQ(gl.auxTexture().kind, AuxKind::SizeBins);
  EXPECT_EQ(gl.memoryStats().aux, s.volume.scan().voxelCount());
  gl.render(frame(render::RenderMode::DvrShaded));
  EXPECT_EQ(gl.auxTexture().kind, AuxKind::None);
  EXPECT_EQ(gl.memoryStats().aux, 0);
  EXPECT_EQ(gl.atlas().budget(), gl.atlasBudget() - gl.memoryStats().fixed());
}

}  // namespace
}  // namespace ctvdb::gpu
