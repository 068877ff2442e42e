// The chamfer passes of sparse/chessboard_distance.h against the definition: the smallest
// max(|dx|, |dy|, |dz|) to a block of the set, saturated at 255.
#include "sparse/chessboard_distance.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

using namespace ctvdb;

TEST(ChessboardDistance, EqualsTheSmallestMaximumOffsetToTheSet) {
  const std::array<std::int64_t, 3> nb{13, 9, 11};
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::uint8_t> in(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]), 0);
    const int count = trial == 0 ? 0 : trial == 1 ? 1 : 1 + static_cast<int>(rng() % 12);
    for (int k = 0; k < count; ++k) in[rng() % in.size()] = 1;
    const std::vector<std::uint8_t> d = sparse::chessboardDistance(in, nb);
    for (std::int64_t z = 0; z < nb[2]; ++z)
      for (std::int64_t y = 0; y < nb[1]; ++y)
        for (std::int64_t x = 0; x < nb[0]; ++x) {
          std::int64_t best = sparse::kChessboardFar;
          for (std::int64_t q = 0; q < static_cast<std::int64_t>(in.size()); ++q)
            if (in[q]) {
              const std::int64_t qx = q % nb[0], qy = (q / nb[0]) % nb[1], qz = q / (nb[0] * nb[1]);
              best = std::min(best, std::max({std::abs(qx - x), std::abs(qy - y), std::abs(qz - z)}));
            }
          ASSERT_EQ(d[(z * nb[1] + y) * nb[0] + x], best) << "trial " << trial << " at " << x << " " << y << " " << z;
        }
  }
}

TEST(ChessboardDistance, SaturatesAt255) {
  const std::array<std::int64_t, 3> nb{300, 1, 1};
  std::vector<std::uint8_t> in(300, 0);
  in[0] = 1;
  const std::vector<std::uint8_t> d = sparse::chessboardDistance(in, nb);
  EXPECT_EQ(d[0], 0);
  EXPECT_EQ(d[254], 254);
  EXPECT_EQ(d[255], 255);
  EXPECT_EQ(d[299], 255);
}
