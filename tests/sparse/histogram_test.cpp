// The tree-based histograms and leaf statistics against a plain dense implementation of the
// definition in sparse/histogram.h, on scans with leaves, tiles, background and partial blocks.
#include "sparse/histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"

using namespace ctvdb;

namespace {

template <typename T>
struct Dense {
  io::ScanInfo info;
  std::vector<T> v;
  double at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    x = std::clamp<std::int64_t>(x, 0, info.dims[0] - 1);
    y = std::clamp<std::int64_t>(y, 0, info.dims[1] - 1);
    z = std::clamp<std::int64_t>(z, 0, info.dims[2] - 1);
    return static_cast<double>(v[(z * info.dims[1] + y) * info.dims[0] + x]);
  }
  double gradient(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const double gx = (at(x + 1, y, z) - at(x - 1, y, z)) / (2 * info.spacing[0]);
    const double gy = (at(x, y + 1, z) - at(x, y - 1, z)) / (2 * info.spacing[1]);
    const double gz = (at(x, y, z + 1) - at(x, y, z - 1)) / (2 * info.spacing[2]);
    return std::sqrt(gx * gx + gy * gy + gz * gz);
  }
};

// A scan with air exactly 0, a constant block region, noisy material and a partial last block.
template <typename T>
Dense<T> makeScan(std::array<std::int64_t, 3> dims, std::array<double, 3> spacing, double lo, double hi) {
  Dense<T> d;
  d.info.dims = dims;
  d.info.spacing = spacing;
  d.info.type = std::is_same_v<T, std::uint8_t>    ? io::VoxelType::UInt8
                : std::is_same_v<T, std::int16_t>  ? io::VoxelType::Int16
                : std::is_same_v<T, std::uint16_t> ? io::VoxelType::UInt16
                                                   : io::VoxelType::Float32;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  d.v.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) {
        double value = 0.0;  // air
        if (x >= 8 && x < 24 && y >= 8 && y < 24) value = hi;  // a constant core: tiles
        else if (x > dims[0] / 2) value = lo + (hi - lo) * noise(rng);  // noisy material
        d.v[i++] = static_cast<T>(value);
      }
  return d;
}

template <typename T>
void expectHistogramsMatch(const Dense<T>& d) {
  io::MemorySource<T> source(d.info, d.v);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const sparse::Histograms h = sparse::computeHistograms(volume, stats.gradientMax);

  double vmin = 1e300, vmax = -1e300, gmax = 0.0;
  for (T v : d.v) {
    vmin = std::min(vmin, static_cast<double>(v));
    vmax = std::max(vmax, static_cast<double>(v));
  }
  const auto& n = d.info.dims;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) gmax = std::max(gmax, d.gradient(x, y, z));
  EXPECT_EQ(volume.info().minValue, vmin);
  EXPECT_EQ(volume.info().maxValue, vmax);
  EXPECT_EQ(stats.gradientMax, gmax);

  std::vector<std::uint64_t> ref2d(256 * 256, 0), ref1d(256, 0);
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) {
        const double v = d.at(x, y, z);
        int db = vmax == vmin ? 0 : static_cast<int>(std::min(255.0, std::floor((v - vmin) * 256 / (vmax - vmin))));
        int gb = gmax == 0 ? 0 : static_cast<int>(std::min(255.0, std::floor(d.gradient(x, y, z) * 256 / gmax)));
        ref2d[gb * 256 + db]++;
        ref1d[db]++;
      }
  EXPECT_EQ(h.density, ref1d);
  EXPECT_EQ(h.densityGradient, ref2d);

  // Leaf statistics against the dense blocks.
  for (std::int64_t bz = 0; bz < stats.blocks[2]; ++bz)
    for (std::int64_t by = 0; by < stats.blocks[1]; ++by)
      for (std::int64_t bx = 0; bx < stats.blocks[0]; ++bx) {
        double lo = 1e300, hi = -1e300, g = 0;
        for (std::int64_t z = bz * 8; z < std::min(n[2], bz * 8 + 8); ++z)
          for (std::int64_t y = by * 8; y < std::min(n[1], by * 8 + 8); ++y)
            for (std::int64_t x = bx * 8; x < std::min(n[0], bx * 8 + 8); ++x) {
              lo = std::min(lo, d.at(x, y, z));
              hi = std::max(hi, d.at(x, y, z));
              g = std::max(g, d.gradient(x, y, z));
            }
        const auto i = stats.index(bx, by, bz);
        ASSERT_EQ(stats.minValue[i], static_cast<float>(lo)) << bx << " " << by << " " << bz;
        ASSERT_EQ(stats.maxValue[i], static_cast<float>(hi));
        ASSERT_EQ(stats.maxGradient[i], static_cast<float>(g));
      }
}

}  // namespace

TEST(Histogram, UInt16MatchesDenseDefinition) {
  expectHistogramsMatch(makeScan<std::uint16_t>({45, 37, 29}, {1, 1, 1}, 1000, 60000));
}

TEST(Histogram, UInt8AnisotropicSpacingMatchesDenseDefinition) {
  expectHistogramsMatch(makeScan<std::uint8_t>({40, 33, 17}, {0.7, 1.3, 2.5}, 10, 250));
}

TEST(Histogram, Int16WithNegativeValuesMatchesDenseDefinition) {
  expectHistogramsMatch(makeScan<std::int16_t>({33, 24, 20}, {3.2, 3.2, 1.5}, -1000, 3000));
}

TEST(Histogram, Float32MatchesDenseDefinition) {
  expectHistogramsMatch(makeScan<float>({31, 18, 9}, {1, 1, 0.5}, -0.25, 1.75));
}

TEST(Histogram, ConstantScanIsAllInBinZero) {
  io::ScanInfo info;
  info.dims = {20, 20, 20};
  info.type = io::VoxelType::UInt16;
  io::MemorySource<std::uint16_t> source(info, std::vector<std::uint16_t>(8000, 1234));
  const auto volume = sparse::ingest(source);
  const auto stats = sparse::computeLeafStats(volume);
  const auto h = sparse::computeHistograms(volume, stats.gradientMax);
  EXPECT_EQ(stats.gradientMax, 0.0);
  EXPECT_EQ(h.at(0, 0), 8000u);
  EXPECT_EQ(h.density[0], 8000u);
}

TEST(Histogram, AirAtZeroStoresFewerLeaves) {
  const auto d = makeScan<std::uint16_t>({64, 64, 64}, {1, 1, 1}, 1000, 60000);
  io::MemorySource<std::uint16_t> source(d.info, d.v);
  const auto volume = sparse::ingest(source);
  EXPECT_LT(volume.leafCount(), volume.blockCount());
  EXPECT_GT(volume.tileBlockCount(), 0);
  for (std::int64_t z = 0; z < 64; z += 5)
    for (std::int64_t y = 0; y < 64; y += 3)
      for (std::int64_t x = 0; x < 64; x += 2)
        ASSERT_EQ(volume.value(x, y, z), d.at(x, y, z));
}
