// LH and feature-size block culling against brute force: every voxel of a block's neighbourhood
// and random samples in its cells (trilinear LH pair / density, nearest size bin, GL_LINEAR table
// lookups) that are visible must leave the block active; and culling removes blocks.
#include "gpu/block_culling_lh_fs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"
#include "tests/gpu/culling_scaffold.h"

using namespace ctvdb;
using namespace ctvdb::culling_test;

namespace {

struct Scan {
  Dense d;
  sparse::Volume volume;
  sparse::LeafStats stats;
};

Scan makeScan(Dense d) {
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  Scan s{d, sparse::ingest(source), {}};
  s.stats = sparse::computeLeafStats(s.volume);
  return s;
}

// Random positions in block b's cells (voxel centres +- half a voxel), clamped to the scan, plus
// every voxel centre of the block and its 26 neighbours.
template <typename F>
bool anyInNeighbourhood(const Dense& d, const std::int64_t b[3], std::mt19937& rng, F&& visibleAt) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::int64_t z = 8 * b[2] - 8; z < 8 * b[2] + 16; ++z)
    for (std::int64_t y = 8 * b[1] - 8; y < 8 * b[1] + 16; ++y)
      for (std::int64_t x = 8 * b[0] - 8; x < 8 * b[0] + 16; ++x) {
        if (x < 0 || y < 0 || z < 0 || x >= d.info.dims[0] || y >= d.info.dims[1] || z >= d.info.dims[2]) continue;
        const double p[3] = {double(x), double(y), double(z)};
        // A voxel centre of a neighbour is reachable only through samples in the neighbour, but a
        // sample in this block blends it: the brute force keeps what the block's own samples see.
        const bool own = x >= 8 * b[0] && x < 8 * b[0] + 8 && y >= 8 * b[1] && y < 8 * b[1] + 8 && z >= 8 * b[2] &&
                         z < 8 * b[2] + 8;
        if (own && visibleAt(p)) return true;
      }
  for (int s = 0; s < 400; ++s) {
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(8.0 * b[a] - 0.5 + 8.0 * u(rng), 0.0, double(d.info.dims[a] - 1));
    if (visibleAt(p)) return true;
  }
  return false;
}

// The LH pair: first = the scan, second = another random scan of the same dims.
gpu::LhPairVolume lhPair(const Dense& first, const Dense& second) {
  gpu::LhPairVolume lh;
  lh.dims = first.info.dims;
  lh.values.resize(first.v.size() * 2);
  for (std::size_t i = 0; i < first.v.size(); ++i) {
    lh.values[2 * i] = first.v[i];
    lh.values[2 * i + 1] = second.v[i];
  }
  return lh;
}

// LH-like pairs: the first value a smooth ramp over the blocks with noise (so a neighbourhood
// spans a few hundred of the 0..1000 values), the second equal to it or shifted per block.
std::pair<Dense, Dense> lhLikeScans(std::mt19937& rng, std::array<std::int64_t, 3> dims) {
  std::uniform_int_distribution<int> noise(-30, 30), shift(-3, 3);
  Dense a;
  a.info.dims = dims;
  a.info.type = io::VoxelType::UInt16;
  a.v.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  Dense b = a;
  const std::int64_t nb[3] = {(dims[0] + 7) / 8, (dims[1] + 7) / 8, (dims[2] + 7) / 8};
  std::vector<int> delta(nb[0] * nb[1] * nb[2]);
  for (auto& d : delta) d = 100 * shift(rng);
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
        const int level = 60 * int(x / 8 + y / 8 + 2 * (z / 8)) + 100;
        a.v[i] = static_cast<std::uint16_t>(std::clamp(level + noise(rng), 0, 1000));
        b.v[i] = static_cast<std::uint16_t>(std::clamp(level + delta[((z / 8) * nb[1] + y / 8) * nb[0] + x / 8], 0, 1000));
      }
  a.v[0] = 0;
  a.v[1] = 1000;  // the range both are normalized with
  return {a, b};
}

// Trilinear of a per-voxel float field at p (indices clamped).
double trilinear(const std::array<std::int64_t, 3>& dims, const float* v, int stride, const double p[3]) {
  std::int64_t b[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    b[a] = static_cast<std::int64_t>(std::floor(p[a]));
    f[a] = p[a] - b[a];
  }
  double s = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const std::int64_t x = std::clamp<std::int64_t>(b[0] + i, 0, dims[0] - 1);
        const std::int64_t y = std::clamp<std::int64_t>(b[1] + j, 0, dims[1] - 1);
        const std::int64_t z = std::clamp<std::int64_t>(b[2] + k, 0, dims[2] - 1);
        const double w = (i ? f[0] : 1 - f[0]) * (j ? f[1] : 1 - f[1]) * (k ? f[2] : 1 - f[2]);
        s += w * v[static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x) * stride];
      }
  return s;
}

// Size bins per block: untagged, too big, pores of a few sizes, or mixed.
gpu::SizeBinVolume randomBins(std::mt19937& rng, const std::array<std::int64_t, 3>& dims) {
  std::uniform_int_distribution<int> kind(0, 4), size(1, 254), spread(0, 6), coin(0, 3);
  gpu::SizeBinVolume bins;
  bins.dims = dims;
  bins.bins.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  const std::int64_t nb[3] = {(dims[0] + 7) / 8, (dims[1] + 7) / 8, (dims[2] + 7) / 8};
  std::vector<int> k(nb[0] * nb[1] * nb[2]), s(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    k[i] = kind(rng);
    s[i] = size(rng);
  }
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) {
        const std::size_t b = static_cast<std::size_t>(((z / 8) * nb[1] + y / 8) * nb[0] + x / 8);
        int v = 0;
        if (k[b] == 1) v = 255;
        else if (k[b] == 2) v = std::clamp(s[b] + spread(rng), 1, 254);
        else if (k[b] == 3) v = coin(rng) == 0 ? std::clamp(s[b] + spread(rng), 1, 254) : 0;
        bins.bins[i++] = static_cast<std::uint8_t>(v);
      }
  return bins;
}

int binAt(const gpu::SizeBinVolume& bins, const double p[3]) {
  std::int64_t i[3];
  for (int a = 0; a < 3; ++a) i[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(p[a] + 0.5)), 0, bins.dims[a] - 1);
  return bins.bins[static_cast<std::size_t>((i[2] * bins.dims[1] + i[1]) * bins.dims[0] + i[0])];
}

io::TransferFunction1D randomTf1d(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  io::TransferFunction1D tf;
  const double c = u(rng), w = 0.02 + 0.1 * u(rng);
  tf.points = {{0.0, {1, 1, 1, 0}}, {std::max(0.0, c - w), {1, 1, 1, 0}}, {c, {1, 1, 1, 0.5}},
               {std::min(1.0, c + w), {1, 1, 1, 0}}, {1.0, {1, 1, 1, 0}}};
  return tf;
}

}  // namespace

TEST(BlockCullingLh, LeafRangesAreTheVoxelsMinAndMax) {
  std::mt19937 rng(11);
  const Dense a = randomScan(rng, {19, 17, 10}), b = randomScan(rng, {19, 17, 10});
  const gpu::LhLeafRanges r = gpu::lhLeafRanges(lhPair(a, b));
  ASSERT_EQ(r.leaves, (std::array<std::int64_t, 3>{3, 3, 2}));
  for (std::int64_t bz = 0; bz < 2; ++bz)
    for (std::int64_t by = 0; by < 3; ++by)
      for (std::int64_t bx = 0; bx < 3; ++bx) {
        double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
        for (std::int64_t z = 8 * bz; z < std::min<std::int64_t>(8 * bz + 8, 10); ++z)
          for (std::int64_t y = 8 * by; y < std::min<std::int64_t>(8 * by + 8, 17); ++y)
            for (std::int64_t x = 8 * bx; x < std::min<std::int64_t>(8 * bx + 8, 19); ++x) {
              lo[0] = std::min(lo[0], a.at(x, y, z));
              hi[0] = std::max(hi[0], a.at(x, y, z));
              lo[1] = std::min(lo[1], b.at(x, y, z));
              hi[1] = std::max(hi[1], b.at(x, y, z));
            }
        const std::size_t i = static_cast<std::size_t>((bz * 3 + by) * 3 + bx);
        EXPECT_EQ(r.firstMin[i], lo[0]);
        EXPECT_EQ(r.firstMax[i], hi[0]);
        EXPECT_EQ(r.secondMin[i], lo[1]);
        EXPECT_EQ(r.secondMax[i], hi[1]);
      }
}

TEST(BlockCullingLh, NoFalseNegativesOnRandomScansAndTfs) {
  std::mt19937 rng(2024);
  std::int64_t active = 0, total = 0;
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE(trial);
    auto [first, second] = lhLikeScans(rng, {37, 29, 19});
    const Scan s = makeScan(first);
    const gpu::LhPairVolume lh = lhPair(s.d, second);
    const io::TransferFunction2D tf = randomTf(rng);
    const std::vector<float> alpha = gpu::lutAlpha(tf.lookupTable());
    // The scan's range [0, 1000] normalizes both LH values.
    const double vmin = s.volume.info().minValue, vmax = s.volume.info().maxValue;
    const auto act = gpu::activeBlocksLh(s.stats, gpu::lhLeafRanges(lh), gpu::OpacitySat2D(alpha), vmin, vmax);
    ASSERT_EQ(static_cast<std::int64_t>(act.size()), s.stats.size());
    const auto norm = [&](double v) { return std::clamp((v - vmin) / (vmax - vmin), 0.0, 1.0); };
    for (std::int64_t bz = 0; bz < s.stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < s.stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < s.stats.blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, by, bz};
          const bool need = anyInNeighbourhood(s.d, b, rng, [&](const double p[3]) {
            const double f = trilinear(lh.dims, lh.values.data(), 2, p), g = trilinear(lh.dims, lh.values.data() + 1, 2, p);
            return lutAlpha(alpha, norm(f), norm(g)) > 0;
          });
          const bool on = act[s.stats.index(bx, by, bz)] != 0;
          if (need) { EXPECT_TRUE(on) << "block " << bx << "," << by << "," << bz; }
          active += on;
          ++total;
        }
  }
  EXPECT_LT(active, total);  // small widgets: culling removes blocks
  EXPECT_GT(active, 0);
}

// A one-bin widget just beside a leaf's (dilated) range of each LH value is blended in by the
// bilinear lookup, so the leaf must stay active; two bins away it is culled.
TEST(BlockCullingLh, OneBinMarginExactly) {
  std::mt19937 rng(99);
  Dense a;
  a.info.dims = {8, 8, 8};
  a.info.type = io::VoxelType::UInt16;
  a.v.assign(512, 0);
  Dense b = a;
  for (std::size_t i = 0; i < 512; ++i) {
    a.v[i] = static_cast<std::uint16_t>(400 + (i % 7) * 10);  // first in [400, 460]
    b.v[i] = static_cast<std::uint16_t>(600 + (i % 5) * 10);  // second in [600, 640]
  }
  a.v[0] = 0;
  a.v[1] = 1020;  // the scan's range: [0, 1020], so a bin is 1020 / 256 values wide
  const Scan s = makeScan(a);
  const gpu::LhLeafRanges r = gpu::lhLeafRanges(lhPair(a, b));
  const double vmin = 0, vmax = 1020;
  const int secondBin = sparse::densityBin(640, vmin, vmax), firstBin = sparse::densityBin(1020, vmin, vmax);
  for (int off : {1, 2}) {
    io::TransferFunction2D tf;  // a column one (two) bins above the second value's max, at the first's max bin
    tf.widgets = {io::Widget::make(io::WidgetKind::Solid, firstBin, 255 - (secondBin + off), 1, 1, {1, 1, 1, 1})};
    const auto act = gpu::activeBlocksLh(s.stats, r, gpu::OpacitySat2D(gpu::lutAlpha(tf.lookupTable())), vmin, vmax);
    EXPECT_EQ(act[0], off == 1 ? 1 : 0) << off;
  }
}

TEST(BlockCullingFs, NoFalseNegativesOnRandomScansBinsAndTfs) {
  std::mt19937 rng(5150);
  std::int64_t active = 0, total = 0;
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE(trial);
    const Scan s = makeScan(randomScan(rng, {23, 17, 12}));
    const gpu::SizeBinVolume bins = randomBins(rng, s.d.info.dims);
    const io::TransferFunction2D tf2 = randomTf(rng);
    const io::TransferFunction1D tf1 = randomTf1d(rng);
    const double vmin = s.volume.info().minValue, vmax = s.volume.info().maxValue;
    const std::vector<float> alpha2 = gpu::lutAlpha(tf2.lookupTable());
    std::vector<float> alpha1;
    for (const auto& e : tf1.lookupTable(vmin, vmax, 256)) alpha1.push_back(e[3]);
    const auto act = gpu::activeBlocksFs(s.stats, gpu::sizeBinLeafRanges(bins), gpu::OpacitySat2D(alpha2),
                                         gpu::OpacitySat1D(alpha1), vmin, vmax);
    for (std::int64_t bz = 0; bz < s.stats.blocks[2]; ++bz)
      for (std::int64_t by = 0; by < s.stats.blocks[1]; ++by)
        for (std::int64_t bx = 0; bx < s.stats.blocks[0]; ++bx) {
          const std::int64_t b[3] = {bx, by, bz};
          const bool need = anyInNeighbourhood(s.d, b, rng, [&](const double p[3]) {
            double v, g;
            s.d.sample(p, &v, &g);
            const double t = (v - vmin) / (vmax - vmin);
            const int bin = binAt(bins, p);
            return bin >= 1 && bin <= 254 ? lutAlpha(alpha2, t, (bin + 0.5) / 256) > 0 : lutAlpha1d(alpha1, t) > 0;
          });
          const bool on = act[s.stats.index(bx, by, bz)] != 0;
          if (need) { EXPECT_TRUE(on) << "block " << bx << "," << by << "," << bz; }
          active += on;
          ++total;
        }
  }
  EXPECT_LT(active, total);
  EXPECT_GT(active, 0);
}

// Pores only (a clear 1D TF): exactly the blocks with a pore voxel in their neighbourhood whose
// size row is visible; untagged-only neighbourhoods are culled.
TEST(BlockCullingFs, PoresOnlyAndTheOneDTableOnly) {
  Dense d;
  d.info.dims = {32, 8, 8};
  d.info.type = io::VoxelType::UInt16;
  d.v.assign(32 * 64, 500);
  d.v[0] = 0;
  d.v[1] = 1000;
  const Scan s = makeScan(d);
  gpu::SizeBinVolume bins;
  bins.dims = d.info.dims;
  bins.bins.assign(32 * 64, 0);
  bins.bins[(4 * 8 + 4) * 32 + 28] = 40;  // one pore voxel of size bin 40 in block 3
  const auto ranges = gpu::sizeBinLeafRanges(bins);
  EXPECT_EQ(ranges.binMin[3], 40.0f);
  EXPECT_EQ(ranges.binMax[3], 40.0f);
  EXPECT_EQ(ranges.other[3], 1.0f);
  EXPECT_GT(ranges.binMin[0], ranges.binMax[0]);  // no pore in block 0
  const std::vector<float> clear1d(256, 0.0f);
  for (int row : {40, 41}) {
    io::TransferFunction2D tf;
    tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 255 - row, 256, 1, {1, 0, 0, 1})};
    const auto act = gpu::activeBlocksFs(s.stats, ranges, gpu::OpacitySat2D(gpu::lutAlpha(tf.lookupTable())),
                                         gpu::OpacitySat1D(clear1d), 0, 1000);
    const std::vector<std::uint8_t> expect = row == 40 ? std::vector<std::uint8_t>{0, 0, 1, 1} : std::vector<std::uint8_t>{0, 0, 0, 0};
    EXPECT_EQ(act, expect) << row;
  }
  // A visible 1D TF at the material's density: every block (each holds untagged voxels).
  std::vector<float> material(256, 0.0f);
  material[128] = 0.5f;
  const auto act = gpu::activeBlocksFs(s.stats, ranges, gpu::OpacitySat2D(std::vector<float>(256 * 256, 0.0f)),
                                       gpu::OpacitySat1D(material), 0, 1000);
  EXPECT_EQ(std::count(act.begin(), act.end(), 1), 4);
}
