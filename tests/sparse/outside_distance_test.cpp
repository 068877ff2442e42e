// The distance to the outside air (sparse/outside_distance.h) against brute force over every
// voxel: the same value, to the bit, at random points and voxel centres, with anisotropic
// spacing, partial border blocks, enclosed air that is not outside, and no outside air at all.
#include "sparse/outside_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/candidate_set.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"

using namespace ctvdb;

namespace {

using Dims = std::array<std::int64_t, 3>;
constexpr std::uint16_t kAir = 1000, kMaterial = 20000;

struct Scan {
  Dims dims;
  std::array<double, 3> spacing;
  std::vector<std::uint16_t> v;
  sparse::Volume volume;
  sparse::FeatureSize fs;
  std::vector<std::uint8_t> outside;
};

// Material in random boxes (a part of several lumps) with air holes inside some; air elsewhere.
Scan makeScan(Dims dims, std::array<double, 3> spacing, std::uint32_t seed, int boxes) {
  Scan s;
  s.dims = dims;
  s.spacing = spacing;
  s.v.assign(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), kAir);
  std::mt19937 rng(seed);
  auto fill = [&](std::uint16_t value, int minSide, int maxSide) {
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const std::int64_t side = std::uniform_int_distribution<std::int64_t>(minSide, maxSide)(rng);
      lo[a] = std::uniform_int_distribution<std::int64_t>(1, std::max<std::int64_t>(1, dims[a] - side - 1))(rng);
      hi[a] = std::min(dims[a] - 2, lo[a] + side);
    }
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) s.v[static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x)] = value;
  };
  for (int b = 0; b < boxes; ++b) fill(kMaterial, 8, 30);
  for (int b = 0; b < boxes / 2; ++b) fill(kAir, 1, 4);  // holes: enclosed air where they land inside material
  io::ScanInfo info;
  info.dims = dims;
  info.type = io::VoxelType::UInt16;
  info.spacing = spacing;
  io::MemorySource<std::uint16_t> source(info, s.v);
  s.volume = sparse::ingest(source);
  sparse::FeatureSizeOptions o;
  o.thresholds = {0.5 * (kAir + kMaterial)};
  o.minSize = 1;
  o.maxSize = 64;
  s.fs = sparse::computeFeatureSize(s.volume, sparse::computeLeafStats(s.volume), o);
  s.outside = sparse::outsideRegions(s.fs);
  return s;
}

double bruteForce(const Scan& s, const std::array<double, 3>& c) {
  double best2 = std::numeric_limits<double>::infinity();
  for (std::int64_t z = 0; z < s.dims[2]; ++z)
    for (std::int64_t y = 0; y < s.dims[1]; ++y)
      for (std::int64_t x = 0; x < s.dims[0]; ++x) {
        if (!s.outside[s.fs.regionOf(x, y, z)]) continue;
        const double dx = (double(x) - c[0]) * s.spacing[0], dy = (double(y) - c[1]) * s.spacing[1],
                     dz = (double(z) - c[2]) * s.spacing[2];
        best2 = std::min(best2, dx * dx + dy * dy + dz * dz);
      }
  return std::sqrt(best2);
}

void expectBruteForce(const Scan& s, std::uint32_t seed, int points) {
  const sparse::OutsideDistance distance(s.fs, s.outside, s.spacing);
  std::mt19937 rng(seed);
  for (int i = 0; i < points; ++i) {
    std::array<double, 3> c;
    for (int a = 0; a < 3; ++a) {
      c[a] = std::uniform_real_distribution<double>(0.0, double(s.dims[a] - 1))(rng);
      if (i % 3 == 0) c[a] = std::round(c[a]);  // voxel centres too, where a rounding tie can matter
    }
    ASSERT_EQ(distance(c), bruteForce(s, c)) << "point " << c[0] << " " << c[1] << " " << c[2];
  }
}

}  // namespace

TEST(OutsideDistance, EqualsBruteForceAtRandomPoints) {
  const Scan s = makeScan({67, 58, 45}, {1.0, 1.0, 1.0}, 7, 6);
  expectBruteForce(s, 11, 300);
}

TEST(OutsideDistance, EqualsBruteForceWithAnisotropicSpacing) {
  const Scan s = makeScan({61, 72, 40}, {0.3, 0.45, 0.7}, 19, 8);
  expectBruteForce(s, 23, 300);
}

// A large part in a little air: most outside blocks lie inside the outside air and stay out of
// the k-d tree, and the result is still the brute-force one.
TEST(OutsideDistance, KeepsOnlyTheOutsideAirsSurfaceBlocks) {
  const Scan s = makeScan({96, 96, 64}, {1.0, 1.0, 1.0}, 5, 1);
  const sparse::OutsideDistance distance(s.fs, s.outside, s.spacing);
  std::size_t outsideBlocks = 0;
  const auto& nb = s.fs.blocks();
  for (std::int64_t b = 0; b < nb[0] * nb[1] * nb[2]; ++b) {
    if (!s.fs.blockIsUniform(b)) {
      ++outsideBlocks;  // a mixed block: counted whether or not it holds outside air (an upper bound)
      continue;
    }
    outsideBlocks += s.outside[s.fs.regionOfBlock(b)] != 0;
  }
  EXPECT_GT(distance.surfaceBlocks(), 0u);
  EXPECT_LT(distance.surfaceBlocks(), outsideBlocks);
  expectBruteForce(s, 3, 200);
}

TEST(OutsideDistance, NoOutsideAirIsInfinitelyFar) {
  Scan s = makeScan({24, 24, 24}, {1.0, 1.0, 1.0}, 1, 0);
  std::fill(s.outside.begin(), s.outside.end(), 0);  // the air as if it were enclosed
  const sparse::OutsideDistance distance(s.fs, s.outside, s.spacing);
  EXPECT_EQ(distance.surfaceBlocks(), 0u);
  EXPECT_TRUE(std::isinf(distance({3.5, 10.0, 20.25})));
}
