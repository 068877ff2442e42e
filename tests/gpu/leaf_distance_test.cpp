// The chessboard leaf distance against a brute-force search, on random grids of several
// densities and shapes, and its edge cases.
#include "gpu/leaf_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

namespace ctvdb::gpu {
namespace {

std::vector<std::uint8_t> bruteForce(const std::vector<std::uint8_t>& active, const std::array<int, 3>& n) {
  std::vector<std::uint8_t> out(active.size());
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        int best = kMaxLeafDistance;
        for (int c = 0; c < n[2]; ++c)
          for (int b = 0; b < n[1]; ++b)
            for (int a = 0; a < n[0]; ++a)
              if (active[(std::size_t(c) * n[1] + b) * n[0] + a])
                best = std::min(best, std::max({std::abs(a - x), std::abs(b - y), std::abs(c - z)}));
        out[(std::size_t(z) * n[1] + y) * n[0] + x] = static_cast<std::uint8_t>(best);
      }
  return out;
}

TEST(LeafDistance, EqualsBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  const std::array<int, 3> shapes[] = {{13, 9, 7}, {1, 20, 3}, {40, 2, 1}, {24, 24, 24}};
  for (const auto& n : shapes)
    for (double density : {0.0005, 0.01, 0.2}) {
      std::bernoulli_distribution on(density);
      std::vector<std::uint8_t> active(std::size_t(n[0]) * n[1] * n[2]);
      for (auto& a : active) a = on(rng) ? 1 : 0;
      EXPECT_EQ(chessboardLeafDistance(active, n), bruteForce(active, n))
          << n[0] << "x" << n[1] << "x" << n[2] << " density " << density;
    }
}

TEST(LeafDistance, OneActiveLeafGivesCubesAroundIt) {
  const std::array<int, 3> n = {40, 40, 40};
  std::vector<std::uint8_t> active(40 * 40 * 40, 0);
  active[(20 * 40 + 20) * 40 + 20] = 255;  // any non-zero byte is active
  const auto d = chessboardLeafDistance(active, n);
  EXPECT_EQ(d[(20 * 40 + 20) * 40 + 20], 0);
  EXPECT_EQ(d[(20 * 40 + 20) * 40 + 23], 3);
  EXPECT_EQ(d[(17 * 40 + 25) * 40 + 22], 5);  // the largest offset, 5 along y
  EXPECT_EQ(d[0], kMaxLeafDistance);          // 20 leaves away: capped
}

TEST(LeafDistance, NoActiveLeafIsTheCapAndAMismatchIsRefused) {
  const std::array<int, 3> n = {3, 4, 5};
  const std::vector<std::uint8_t> none(60, 0);
  EXPECT_EQ(chessboardLeafDistance(none, n), std::vector<std::uint8_t>(60, kMaxLeafDistance));
  EXPECT_THROW(chessboardLeafDistance(std::vector<std::uint8_t>(59, 0), n), std::invalid_argument);
}

}  // namespace
}  // namespace ctvdb::gpu
