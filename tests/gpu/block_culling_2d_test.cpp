// 2D block culling against brute force: the summed-area table's rectangle counts, and the active
// blocks of the density x gradient-magnitude mode (no false negatives over every voxel and random
// trilinear samples of a block's neighbourhood, with a bilinear LUT lookup).
#include "gpu/block_culling_2d.h"
#include "gpu/sample_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "io/transfer_function_2d.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"
#include "tests/gpu/culling_scaffold.h"

using namespace ctvdb;
using gpu::OpacitySat2D;
using namespace ctvdb::culling_test;

namespace {

// Checks every block of `d` against brute force for `tf`; returns the number of active blocks.
int checkNoFalseNegatives(const Dense& d, const io::TransferFunction2D& tf, std::mt19937& rng, int* blocks) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const double vmin = volume.info().minValue, vmax = volume.info().maxValue, gmax = stats.gradientMax;
  EXPECT_GT(gmax, 0.0);
  const std::vector<float> alpha = gpu::lutAlpha(tf.lookupTable());
  // The raycaster's culling: the samples' support and the upper neighbours' gradients.
  const auto active = gpu::activeBlocksGm(stats, gpu::sampleSupportRanges(volume, stats),
                                          gpu::upperNeighbourMax(stats, stats.maxGradient), OpacitySat2D(alpha), vmin, vmax);
  const auto wide = gpu::activeBlocksGm(stats, OpacitySat2D(alpha), vmin, vmax);
  EXPECT_EQ(static_cast<std::int64_t>(active.size()), stats.size());
  const auto visible = [&](double v, double g) { return lutAlpha(alpha, (v - vmin) / (vmax - vmin), g / gmax) > 0; };
  int activeCount = 0;
  for (std::int64_t bz = 0; bz < stats.blocks[2]; ++bz)
    for (std::int64_t by = 0; by < stats.blocks[1]; ++by)
      for (std::int64_t bx = 0; bx < stats.blocks[0]; ++bx) {
        const std::int64_t b[3] = {bx, by, bz};
        bool need = false;
        double blockG = 0;
        for (std::int64_t z = 8 * bz; z < std::min<std::int64_t>(8 * bz + 8, d.info.dims[2]); ++z)
          for (std::int64_t y = 8 * by; y < std::min<std::int64_t>(8 * by + 8, d.info.dims[1]); ++y)
            for (std::int64_t x = 8 * bx; x < std::min<std::int64_t>(8 * bx + 8, d.info.dims[0]); ++x) {
              const auto g = d.gradient(x, y, z);
              blockG = std::max(blockG, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
            }
        // The test's gradient is the library's.
        EXPECT_NEAR(blockG, stats.maxGradient[stats.index(bx, by, bz)], 1e-3 * (1 + blockG));
        // Every voxel a sample of the block blends: 8b .. 8b + 8 per axis.
        for (std::int64_t z = 8 * bz; z <= 8 * bz + 8 && !need; ++z)
          for (std::int64_t y = 8 * by; y <= 8 * by + 8 && !need; ++y)
            for (std::int64_t x = 8 * bx; x <= 8 * bx + 8 && !need; ++x) {
              if (x < 0 || y < 0 || z < 0 || x >= d.info.dims[0] || y >= d.info.dims[1] || z >= d.info.dims[2]) continue;
              const auto g = d.gradient(x, y, z);
              need = visible(d.at(x, y, z), std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
            }
        // Trilinear samples anywhere in the block's cells ([8b, 8b + 8) per axis, clamped to the scan).
        for (int s = 0; s < 300 && !need; ++s) {
          double p[3];
          for (int a = 0; a < 3; ++a)
            p[a] = std::min(8.0 * b[a] + 8.0 * u(rng) * 0.9999, static_cast<double>(d.info.dims[a] - 1));
          double v, g;
          d.sample(p, &v, &g);
          need = visible(v, g);
        }
        const bool act = active[stats.index(bx, by, bz)] != 0;
        EXPECT_LE(act, wide[stats.index(bx, by, bz)] != 0) << "the support is within the neighbourhood";
        activeCount += act;
        if (need) { EXPECT_TRUE(act) << "block " << bx << "," << by << "," << bz; }
      }
  *blocks = static_cast<int>(stats.size());
  return activeCount;
}

}  // namespace

TEST(OpacitySat2D, RectangleCountsMatchBruteForce) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> bin(-20, 275);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int w : {256, 17}) {
    const int h = w == 256 ? 256 : 9;
    std::vector<float> alpha(static_cast<std::size_t>(w) * h);
    for (auto& a : alpha) a = u(rng) < 0.05 ? static_cast<float>(u(rng)) : 0.0f;
    const OpacitySat2D sat(alpha, w, h);
    for (int q = 0; q < 2000; ++q) {
      const int x0 = bin(rng), x1 = bin(rng), y0 = bin(rng), y1 = bin(rng);
      const int lx = std::clamp(std::min(x0, x1), 0, w - 1), hx = std::clamp(std::max(x0, x1), 0, w - 1);
      const int ly = std::clamp(std::min(y0, y1), 0, h - 1), hy = std::clamp(std::max(y0, y1), 0, h - 1);
      std::uint32_t n = 0;
      for (int y = ly; y <= hy; ++y)
        for (int x = lx; x <= hx; ++x) n += alpha[static_cast<std::size_t>(y) * w + x] > 0 ? 1 : 0;
      ASSERT_EQ(sat.count(x0, x1, y0, y1), n) << x0 << " " << x1 << " " << y0 << " " << y1;
      ASSERT_EQ(sat.anyVisible(x0, x1, y0, y1), n > 0);
    }
  }
  std::vector<float> one(256 * 256, 0.0f);
  one[100 * 256 + 30] = 0.5f;  // density bin 30, gradient bin 100
  const OpacitySat2D sat(one);
  EXPECT_TRUE(sat.anyVisible(30, 30, 100, 100));
  EXPECT_TRUE(sat.anyVisible(0, 255, 0, 255));
  EXPECT_FALSE(sat.anyVisible(31, 255, 0, 255));
  EXPECT_FALSE(sat.anyVisible(0, 255, 101, 255));
  EXPECT_FALSE(sat.anyVisible(0, 29, 0, 255));
  EXPECT_THROW(OpacitySat2D(std::vector<float>(10, 0.0f)), std::invalid_argument);
}

TEST(BlockCulling2D, NoFalseNegativesOnRandomScansAndTfs) {
  std::mt19937 rng(4242);
  int totalActive = 0, totalBlocks = 0;
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE(trial);
    const Dense d = randomScan(rng, {21, 19, 13});
    int blocks = 0;
    totalActive += checkNoFalseNegatives(d, randomTf(rng), rng, &blocks);
    totalBlocks += blocks;
  }
  EXPECT_LT(totalActive, totalBlocks);  // small widgets: culling removes something
}

// One-bin widgets just beside a block's density or gradient bins: only the linear lookup's
// blending makes them visible there, so the one-bin margin is needed.
TEST(BlockCulling2D, AdjacentBinsThatALinearLookupBlendsIn) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 16; ++trial) {
    SCOPED_TRACE(trial);
    const Dense d = randomScan(rng, {64, 48, 16}, /*air=*/false);
    io::MemorySource<std::uint16_t> source(d.info, d.v);
    const sparse::Volume volume = sparse::ingest(source);
    const sparse::LeafStats stats = sparse::computeLeafStats(volume);
    const double vmin = volume.info().minValue, vmax = volume.info().maxValue;
    io::TransferFunction2D tf;
    std::uniform_int_distribution<std::int64_t> pick(0, stats.size() - 1);
    for (int k = 0; k < 4; ++k) {
      // A random block's range over its 26 neighbours.
      const std::int64_t b = pick(rng);
      const std::int64_t bx = b % stats.blocks[0], by = (b / stats.blocks[0]) % stats.blocks[1],
                         bz = b / (stats.blocks[0] * stats.blocks[1]);
      float lo = stats.minValue[b], hi = stats.maxValue[b], gm = stats.maxGradient[b];
      for (std::int64_t z = std::max<std::int64_t>(0, bz - 1); z <= std::min(stats.blocks[2] - 1, bz + 1); ++z)
        for (std::int64_t y = std::max<std::int64_t>(0, by - 1); y <= std::min(stats.blocks[1] - 1, by + 1); ++y)
          for (std::int64_t x = std::max<std::int64_t>(0, bx - 1); x <= std::min(stats.blocks[0] - 1, bx + 1); ++x) {
            const std::int64_t i = stats.index(x, y, z);
            lo = std::min(lo, stats.minValue[i]);
            hi = std::max(hi, stats.maxValue[i]);
            gm = std::max(gm, stats.maxGradient[i]);
          }
      const int hiBin = sparse::densityBin(hi, vmin, vmax);
      const int loBin = sparse::densityBin(lo, vmin, vmax);
      const int gBin = sparse::gradientBin(gm, stats.gradientMax);
      if (trial % 2 == 0) {  // a column beside the density range, all gradients
        const int c = hiBin + 1 < 256 && (k % 2 || loBin == 0) ? hiBin + 1 : loBin - 1;
        if (c >= 0 && c < 256) tf.widgets.push_back(io::Widget::make(io::WidgetKind::Solid, c, 0, 1, 256, {1, 1, 1, 1}));
      } else if (gBin + 1 < 256) {  // the row above the max gradient, all densities
        tf.widgets.push_back(io::Widget::make(io::WidgetKind::Solid, 0, 255 - (gBin + 1), 256, 1, {1, 1, 1, 1}));
      }
    }
    int blocks = 0;
    checkNoFalseNegatives(d, tf, rng, &blocks);
  }
}

TEST(BlockCulling2D, HomogeneousAirIsCulledAndMaterialBoundariesKept) {
  Dense d;
  d.info.dims = {40, 40, 40};
  d.info.type = io::VoxelType::UInt16;
  d.v.assign(40 * 40 * 40, 0);
  for (std::int64_t z = 0; z < 16; ++z)
    for (std::int64_t y = 0; y < 16; ++y)
      for (std::int64_t x = 0; x < 16; ++x) d.v[(z * 40 + y) * 40 + x] = 1000;
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const double vmin = volume.info().minValue, vmax = volume.info().maxValue;
  // Only material with high gradient (the boundary of the cube) is visible.
  io::TransferFunction2D tf;
  tf.widgets.push_back(io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 128, {1, 1, 1, 1}));  // top half
  const auto active = gpu::activeBlocksGm(stats, OpacitySat2D(gpu::lutAlpha(tf.lookupTable())), vmin, vmax);
  // Voxels next to the cube's faces (one coordinate 15 or 16, the others <= 15) have gradients;
  // they lie in the blocks G = {b in {0,1,2}^3: at most one coordinate 2, b != 0}. Active: G and
  // its 26-neighbourhood.
  auto inG = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    if (x < 0 || y < 0 || z < 0 || x > 2 || y > 2 || z > 2) return false;
    return (x == 2) + (y == 2) + (z == 2) <= 1 && x + y + z > 0;
  };
  int count = 0;
  for (std::int64_t bz = 0; bz < 5; ++bz)
    for (std::int64_t by = 0; by < 5; ++by)
      for (std::int64_t bx = 0; bx < 5; ++bx) {
        bool expect = false;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) expect = expect || inG(bx + dx, by + dy, bz + dz);
        EXPECT_EQ(active[stats.index(bx, by, bz)] != 0, expect) << bx << "," << by << "," << bz;
        count += active[stats.index(bx, by, bz)];
      }
  EXPECT_LT(count, 125);
  EXPECT_EQ(active[stats.index(3, 3, 3)], 0);
  EXPECT_EQ(active[stats.index(0, 0, 0)], 1);
  // Only low gradients and high densities: the cube's blocks and their neighbours, no far air.
  io::TransferFunction2D solid;
  solid.widgets.push_back(io::Widget::make(io::WidgetKind::Solid, 200, 250, 56, 6, {1, 1, 1, 1}));
  const auto a2 = gpu::activeBlocksGm(stats, OpacitySat2D(gpu::lutAlpha(solid.lookupTable())), vmin, vmax);
  for (std::int64_t bz = 0; bz < 5; ++bz)
    for (std::int64_t by = 0; by < 5; ++by)
      for (std::int64_t bx = 0; bx < 5; ++bx)
        EXPECT_EQ(a2[stats.index(bx, by, bz)] != 0, bx <= 2 && by <= 2 && bz <= 2) << bx << "," << by << "," << bz;
  // Nothing visible: nothing active.
  const auto none = gpu::activeBlocksGm(stats, OpacitySat2D(std::vector<float>(256 * 256, 0.0f)), vmin, vmax);
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}
