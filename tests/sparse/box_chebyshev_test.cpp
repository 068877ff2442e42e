// The separable Chebyshev distance in a box (sparse/box_chebyshev.h) against a breadth-first
// search over 26 neighbours that never leaves the box: the same distance at every voxel, for
// random boxes (thin ones too), random sets and every cap the pore measurement uses.
#include "sparse/box_chebyshev.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

using namespace ctvdb;

namespace {

std::vector<std::uint8_t> bfs(const std::array<std::int64_t, 3>& size, const std::vector<std::int64_t>& from, int cap) {
  const std::int64_t sx = size[0], sy = size[1], sz = size[2];
  std::vector<std::uint8_t> d(static_cast<std::size_t>(sx * sy * sz), sparse::kBoxFar);
  std::vector<std::int64_t> frontier, next;
  for (const std::int64_t i : from)
    if (d[i] != 0) {
      d[i] = 0;
      frontier.push_back(i);
    }
  for (int step = 1; step <= cap && !frontier.empty(); ++step) {
    next.clear();
    for (const std::int64_t i : frontier) {
      const std::int64_t x = i % sx, y = (i / sx) % sy, z = i / (sx * sy);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::int64_t qx = x + dx, qy = y + dy, qz = z + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx >= sx || qy >= sy || qz >= sz) continue;
            const std::int64_t q = (qz * sy + qy) * sx + qx;
            if (d[q] != sparse::kBoxFar) continue;
            d[q] = static_cast<std::uint8_t>(step);
            next.push_back(q);
          }
    }
    std::swap(frontier, next);
  }
  return d;
}

}  // namespace

TEST(BoxChebyshev, EqualsABreadthFirstSearch) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    std::array<std::int64_t, 3> size;
    for (auto& s : size) s = 1 + static_cast<std::int64_t>(rng() % (trial % 3 == 0 ? 4 : 20));
    const std::int64_t n = size[0] * size[1] * size[2];
    std::vector<std::int64_t> from;
    const int count = trial % 5 == 0 ? 0 : 1 + static_cast<int>(rng() % 12);  // some with no set at all
    for (int k = 0; k < count; ++k) from.push_back(static_cast<std::int64_t>(rng() % n));
    if (trial % 7 == 0 && !from.empty()) from.push_back(from.front());  // a voxel listed twice
    for (int cap : {1, 2, 4}) {
      const auto got = sparse::boxChebyshevDistance(size, from, cap);
      const auto want = bfs(size, from, cap);
      ASSERT_EQ(got, want) << "trial " << trial << " cap " << cap << " box " << size[0] << "x" << size[1] << "x" << size[2];
    }
  }
}

TEST(BoxChebyshev, ADiagonalStepCostsOne) {
  const std::array<std::int64_t, 3> size{9, 9, 9};
  const auto d = sparse::boxChebyshevDistance(size, {(4 * 9 + 4) * 9 + 4}, 4);
  EXPECT_EQ(d[(4 * 9 + 4) * 9 + 4], 0);
  EXPECT_EQ(d[(0 * 9 + 0) * 9 + 0], 4);  // the corner: 4 steps along the diagonal
  EXPECT_EQ(d[(4 * 9 + 2) * 9 + 7], 3);
  const auto capped = sparse::boxChebyshevDistance(size, {(4 * 9 + 4) * 9 + 4}, 3);
  EXPECT_EQ(capped[0], sparse::kBoxFar);
}
