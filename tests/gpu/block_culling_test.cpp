// Block culling against brute force: a block that any voxel or trilinear sample of its
// neighbourhood makes visible must be active (no false negatives), and hidden air stays culled.
// The blocks' sample support (gpu/sample_support.h) is the brute-force range of the voxels its
// samples read, and a block is active with it exactly where one of its samples is visible.
#include "gpu/block_culling.h"
#include "gpu/sample_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "tests/gpu/culling_scaffold.h"
#include "io/transfer_function_1d.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"

using namespace ctvdb;
using gpu::OpacitySat1D;
using culling_test::Dense;
using culling_test::randomScan;

namespace {

// Narrow opaque spikes and zero-opacity gaps, so that interpolation between entries matters.
io::TransferFunction1D randomTf(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  io::TransferFunction1D tf;
  const int spikes = 1 + static_cast<int>(u(rng) * 3);
  for (int s = 0; s < spikes; ++s) {
    const double c = u(rng), w = 0.003 + 0.02 * u(rng);
    tf.points.push_back({c - w, {1, 1, 1, 0}});
    tf.points.push_back({c, {1, 1, 1, 0.5 + 0.5 * u(rng)}});
    tf.points.push_back({c + w, {1, 1, 1, 0}});
  }
  std::sort(tf.points.begin(), tf.points.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  return tf;
}

// The TF's opacity at normalized density t, as a linear lookup between entry centres does it.
double lutAlpha(const std::vector<float>& alpha, double t) {
  const double x = std::clamp(t, 0.0, 1.0) * (alpha.size() - 1);
  const std::size_t i0 = static_cast<std::size_t>(std::floor(x));
  const std::size_t i1 = std::min(alpha.size() - 1, i0 + 1);
  const double f = x - i0;
  return (1 - f) * alpha[i0] + f * alpha[i1];
}

// A random scan (21 x 19 x 13) and TF: the scan, its volume and statistics, and the TF's opacities.
struct RandomCase {
  Dense d;
  sparse::Volume volume;
  sparse::LeafStats stats;
  double vmin = 0, vmax = 0;
  std::vector<float> alpha;
  double norm(double v) const { return (v - vmin) / (vmax - vmin); }
};

RandomCase randomCase(std::mt19937& rng) {
  RandomCase c;
  c.d = randomScan(rng, {21, 19, 13});
  io::MemorySource<std::uint16_t> source(c.d.info, c.d.v);
  c.volume = sparse::ingest(source);
  c.stats = sparse::computeLeafStats(c.volume);
  c.vmin = c.volume.info().minValue;
  c.vmax = c.volume.info().maxValue;
  const io::TransferFunction1D tf = randomTf(rng);
  for (const auto& e : tf.lookupTable(c.vmin, c.vmax)) c.alpha.push_back(e[3]);
  return c;
}

}  // namespace

TEST(OpacitySat1D, CountsEntriesTouchedByLinearLookup) {
  std::vector<float> alpha(256, 0.0f);
  alpha[100] = 0.5f;
  const OpacitySat1D sat(alpha);
  EXPECT_TRUE(sat.anyVisible(100 / 255.0, 100 / 255.0));
  EXPECT_TRUE(sat.anyVisible(99.5 / 255.0, 99.6 / 255.0));   // blends 99 and 100
  EXPECT_TRUE(sat.anyVisible(100.2 / 255.0, 100.3 / 255.0)); // blends 100 and 101
  EXPECT_FALSE(sat.anyVisible(98.2 / 255.0, 98.9 / 255.0));
  EXPECT_FALSE(sat.anyVisible(101.1 / 255.0, 0.9));
  EXPECT_TRUE(sat.anyVisible(0.0, 1.0));
  EXPECT_FALSE(sat.anyVisible(-5.0, 0.0));  // clamped to entry 0
  EXPECT_FALSE(OpacitySat1D(std::vector<float>(256, 0.0f)).anyVisible(0.0, 1.0));
}

TEST(BlockCulling, NoFalseNegativesOnRandomScansAndTfs) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(trial);
    const RandomCase c = randomCase(rng);
    const auto active = gpu::activeBlocks(gpu::neighbourhoodRanges(c.stats), OpacitySat1D(c.alpha), c.vmin, c.vmax);
    ASSERT_EQ(static_cast<std::int64_t>(active.size()), c.stats.size());
    const auto norm = [&](double v) { return c.norm(v); };
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int needed = 0, activeCount = 0;
    for (std::int64_t bz = 0; bz < c.stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < c.stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < c.stats.blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, by, bz};
          bool need = false;
          // Every voxel of the block and its 26 neighbours.
          for (std::int64_t z = 8 * bz - 8; z < 8 * bz + 16 && !need; ++z)
            for (std::int64_t y = 8 * by - 8; y < 8 * by + 16 && !need; ++y)
              for (std::int64_t x = 8 * bx - 8; x < 8 * bx + 16 && !need; ++x) {
                if (x < 0 || y < 0 || z < 0 || x >= c.d.info.dims[0] || y >= c.d.info.dims[1] || z >= c.d.info.dims[2]) continue;
                need = lutAlpha(c.alpha, norm(c.d.at(x, y, z))) > 0;
              }
          // Trilinear samples anywhere in the block's cells (voxel centres +- half a voxel).
          for (int s = 0; s < 400 && !need; ++s) {
            double p[3];
            for (int a = 0; a < 3; ++a)
              p[a] = std::clamp(8.0 * b[a] - 0.5 + 8.0 * u(rng), 0.0, static_cast<double>(c.d.info.dims[a] - 1));
            double value = 0, gm = 0;
            c.d.sample(p, &value, &gm);
            need = lutAlpha(c.alpha, norm(value)) > 0;
          }
          const bool act = active[c.stats.index(bx, by, bz)] != 0;
          needed += need;
          activeCount += act;
          if (need) { EXPECT_TRUE(act) << "block " << bx << "," << by << "," << bz; }
        }
    EXPECT_LE(needed, activeCount);
  }
}

TEST(BlockCulling, HiddenAirStaysCulled) {
  Dense d;
  d.info.dims = {40, 40, 40};
  d.info.type = io::VoxelType::UInt16;
  d.v.assign(40 * 40 * 40, 0);
  for (std::int64_t z = 0; z < 16; ++z)
    for (std::int64_t y = 0; y < 16; ++y)
      for (std::int64_t x = 0; x < 16; ++x) d.v[(z * 40 + y) * 40 + x] = static_cast<std::uint16_t>(800 + (x * 7 + y * 3) % 50);
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const double vmin = volume.info().minValue, vmax = volume.info().maxValue;
  ASSERT_EQ(vmin, 0.0);
  std::vector<float> alpha;
  for (const auto& e : io::transferFunctionPreset("part").lookupTable(vmin, vmax)) alpha.push_back(e[3]);
  const auto active = gpu::activeBlocks(gpu::neighbourhoodRanges(stats), OpacitySat1D(alpha), vmin, vmax);
  // Material in blocks 0..1 per axis: blocks 0..2 are active (neighbours), 3..4 are pure air.
  int count = 0;
  for (std::int64_t bz = 0; bz < 5; ++bz)
    for (std::int64_t by = 0; by < 5; ++by)
      for (std::int64_t bx = 0; bx < 5; ++bx) {
        const bool expect = bx <= 2 && by <= 2 && bz <= 2;
        EXPECT_EQ(active[stats.index(bx, by, bz)] != 0, expect) << bx << "," << by << "," << bz;
        count += active[stats.index(bx, by, bz)];
      }
  EXPECT_EQ(count, 27);
  // By the samples' support, block 2 is air too: its samples read voxels 16..24 only.
  const auto support = gpu::activeBlocks(gpu::sampleSupportRanges(volume, stats), OpacitySat1D(alpha), vmin, vmax);
  for (std::int64_t bz = 0; bz < 5; ++bz)
    for (std::int64_t by = 0; by < 5; ++by)
      for (std::int64_t bx = 0; bx < 5; ++bx)
        EXPECT_EQ(support[stats.index(bx, by, bz)] != 0, bx <= 1 && by <= 1 && bz <= 1) << bx << "," << by << "," << bz;
  // Transparent everywhere: nothing is active.
  const auto none = gpu::activeBlocks(gpu::neighbourhoodRanges(stats), OpacitySat1D(std::vector<float>(256, 0.0f)), vmin, vmax);
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(BlockCulling, IsoBlocksReachTheIsoValueInTheirNeighbourhood) {
  std::mt19937 rng(99);
  const Dense d = randomScan(rng, {30, 17, 20});
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  for (double iso : {0.0, 250.0, 499.5, 1000.0}) {
    const auto active = gpu::activeBlocksIso(gpu::neighbourhoodRanges(stats), iso);
    for (std::int64_t bz = 0; bz < stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < stats.blocks[0]; ++bx) {
          double lo = 1e300, hi = -1e300;
          for (std::int64_t z = 8 * bz - 8; z < 8 * bz + 16; ++z)
            for (std::int64_t y = 8 * by - 8; y < 8 * by + 16; ++y)
              for (std::int64_t x = 8 * bx - 8; x < 8 * bx + 16; ++x) {
                if (x < 0 || y < 0 || z < 0 || x >= d.info.dims[0] || y >= d.info.dims[1] || z >= d.info.dims[2]) continue;
                lo = std::min(lo, d.at(x, y, z));
                hi = std::max(hi, d.at(x, y, z));
              }
          EXPECT_EQ(active[stats.index(bx, by, bz)] != 0, iso <= hi) << iso << " " << bx << "," << by << "," << bz;
        }
  }
}

namespace {

// The brute-force range of the voxels a sample of block b reads: 8b .. 8b + 8 per axis, clamped
// to the scan (a sample at p, clamped, is block floor(p) >> 3's and blends floor(p) and floor(p) + 1);
// with below = 1, above = 2 (8b - 1 .. 8b + 9) what a pre-integrated segment of a voxel reads.
void supportRange(const Dense& d, const std::int64_t b[3], double* lo, double* hi, int below = 0, int above = 1) {
  *lo = 1e300;
  *hi = -1e300;
  for (std::int64_t z = std::max<std::int64_t>(8 * b[2] - below, 0); z <= std::min(8 * b[2] + 7 + above, d.info.dims[2] - 1); ++z)
    for (std::int64_t y = std::max<std::int64_t>(8 * b[1] - below, 0); y <= std::min(8 * b[1] + 7 + above, d.info.dims[1] - 1); ++y)
      for (std::int64_t x = std::max<std::int64_t>(8 * b[0] - below, 0); x <= std::min(8 * b[0] + 7 + above, d.info.dims[0] - 1); ++x) {
        *lo = std::min(*lo, d.at(x, y, z));
        *hi = std::max(*hi, d.at(x, y, z));
      }
}

}  // namespace

TEST(SampleSupport, RangesAreTheVoxelsItsSamplesRead) {
  std::mt19937 rng(2024);
  for (const std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{21, 19, 13}, {16, 24, 8}, {9, 40, 33}, {41, 34, 27}}) {
    const Dense d = randomScan(rng, dims);
    io::MemorySource<std::uint16_t> source(d.info, d.v);
    const sparse::Volume volume = sparse::ingest(source);
    const sparse::LeafStats stats = sparse::computeLeafStats(volume);
    const gpu::BlockRanges r = gpu::sampleSupportRanges(volume, stats);
    const gpu::BlockRanges segment = gpu::segmentSupportRanges(volume, stats);
    ASSERT_EQ(static_cast<std::int64_t>(r.lo.size()), stats.size());
    ASSERT_EQ(static_cast<std::int64_t>(r.hi.size()), stats.size());
    ASSERT_EQ(static_cast<std::int64_t>(segment.lo.size()), stats.size());
    int wider = 0;
    for (std::int64_t bz = 0; bz < stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < stats.blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, by, bz};
          double lo, hi;
          supportRange(d, b, &lo, &hi);
          const std::int64_t i = stats.index(bx, by, bz);
          EXPECT_EQ(r.lo[i], lo) << bx << "," << by << "," << bz;
          EXPECT_EQ(r.hi[i], hi) << bx << "," << by << "," << bz;
          wider += r.lo[i] < stats.minValue[i] || r.hi[i] > stats.maxValue[i];
          supportRange(d, b, &lo, &hi, 1, 2);
          EXPECT_EQ(segment.lo[i], lo) << "segment " << bx << "," << by << "," << bz;
          EXPECT_EQ(segment.hi[i], hi) << "segment " << bx << "," << by << "," << bz;
        }
    EXPECT_GT(wider, 0) << "no block's support reached past its own voxels";
  }
}

// An int16 scan is stored offset by 32768: the support is in values as read, like the statistics.
TEST(SampleSupport, RangesAreValuesAsRead) {
  io::ScanInfo info;
  info.dims = {12, 8, 8};
  info.type = io::VoxelType::Int16;
  std::vector<std::int16_t> v(12 * 8 * 8, -1000);
  v[(3 * 8 + 2) * 12 + 8] = 500;  // x = 8: block 1's voxel, block 0's upper layer
  io::MemorySource<std::int16_t> source(info, v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const gpu::BlockRanges r = gpu::sampleSupportRanges(volume, stats);
  EXPECT_EQ(stats.maxValue[0], -1000.0f);
  EXPECT_EQ(r.lo[0], -1000.0f);
  EXPECT_EQ(r.hi[0], 500.0f);
  EXPECT_EQ(r.hi[1], 500.0f);
}

// With the support, a block is active exactly where a trilinear sample of its cells can be
// visible by the ranges: no false negatives, and every active block holds a visible voxel of its support.
TEST(SampleSupport, ActiveWhereItsSamplesCanBeVisible) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(trial);
    const RandomCase c = randomCase(rng);
    const OpacitySat1D sat(c.alpha);
    const auto active = gpu::activeBlocks(gpu::sampleSupportRanges(c.volume, c.stats), sat, c.vmin, c.vmax);
    const auto wide = gpu::activeBlocks(gpu::neighbourhoodRanges(c.stats), sat, c.vmin, c.vmax);
    const auto norm = [&](double v) { return c.norm(v); };
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::int64_t bz = 0; bz < c.stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < c.stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < c.stats.blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, by, bz};
          const std::int64_t i = c.stats.index(bx, by, bz);
          double lo, hi;
          supportRange(c.d, b, &lo, &hi);
          EXPECT_EQ(active[i] != 0, sat.anyVisible(norm(lo), norm(hi))) << bx << "," << by << "," << bz;
          EXPECT_LE(active[i], wide[i]) << "the support is within the neighbourhood";
          if (active[i]) continue;
          // Trilinear samples of the block's cells: [8b, 8b + 8) per axis, clamped to the scan.
          for (int s = 0; s < 400; ++s) {
            double p[3];
            for (int a = 0; a < 3; ++a)
              p[a] = std::min(8.0 * b[a] + 8.0 * u(rng) * 0.9999, static_cast<double>(c.d.info.dims[a] - 1));
            double value = 0, gm = 0;
            c.d.sample(p, &value, &gm);
            ASSERT_EQ(lutAlpha(c.alpha, norm(value)), 0.0) << "a culled block's sample is visible: " << bx << "," << by << "," << bz;
          }
        }
  }
}
