// The bit-mask flood fill of one block (sparse/block_components.h) against a breadth-first
// search over the voxels: the same components, numbered in order of their first voxel, for 6
// and 26 neighbours, partial blocks, noise of several classes and long winding components.
#include "sparse/block_components.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <random>

using namespace ctvdb;

namespace {

struct Labels {
  std::uint16_t label[512];
  std::uint16_t first[512];
  int count = 0;
};

Labels bfs(const std::uint8_t (&cls)[512], bool connectivity26) {
  Labels out;
  bool seen[512] = {};
  for (int o = 0; o < 512; ++o) {
    if (cls[o] == sparse::kNoClass || seen[o]) continue;
    out.first[out.count] = static_cast<std::uint16_t>(o);
    std::deque<int> queue{o};
    seen[o] = true;
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop_front();
      out.label[v] = static_cast<std::uint16_t>(out.count);
      const int x = v >> 6, y = (v >> 3) & 7, z = v & 7;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (steps == 0 || (!connectivity26 && steps > 1)) continue;
            const int qx = x + dx, qy = y + dy, qz = z + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx > 7 || qy > 7 || qz > 7) continue;
            const int q = (qx << 6) | (qy << 3) | qz;
            if (seen[q] || cls[q] != cls[v]) continue;
            seen[q] = true;
            queue.push_back(q);
          }
    }
    ++out.count;
  }
  return out;
}

void expectSameAsBfs(const std::uint8_t (&cls)[512], bool connectivity26) {
  Labels got;
  got.count = sparse::labelBlockComponents(cls, connectivity26, got.label, got.first);
  const Labels want = bfs(cls, connectivity26);
  ASSERT_EQ(got.count, want.count);
  for (int k = 0; k < want.count; ++k) EXPECT_EQ(got.first[k], want.first[k]) << "component " << k;
  for (int o = 0; o < 512; ++o) {
    if (cls[o] != sparse::kNoClass) {
      ASSERT_EQ(got.label[o], want.label[o]) << "voxel " << o;
    }
  }
}

// Random classes (0 .. classes-1) with probability `p1` of class 1 among two, inside an extent.
void randomBlock(std::mt19937& rng, int classes, double p1, const int (&extent)[3], std::uint8_t (&cls)[512]) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int o = 0; o < 512; ++o) {
    const int x = o >> 6, y = (o >> 3) & 7, z = o & 7;
    if (x >= extent[0] || y >= extent[1] || z >= extent[2]) {
      cls[o] = sparse::kNoClass;
      continue;
    }
    cls[o] = classes == 2 ? (u(rng) < p1 ? 1 : 0) : static_cast<std::uint8_t>(rng() % classes);
  }
}

}  // namespace

TEST(BlockComponents, RandomBlocksMatchABreadthFirstSearch) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 400; ++trial) {
    int extent[3] = {8, 8, 8};
    if (trial % 4 == 3)
      for (int& e : extent) e = 1 + static_cast<int>(rng() % 8);
    const int classes = trial % 5 == 0 ? 4 : 2;
    const double p1 = (trial % 7 + 1) / 8.0;  // from sparse speckle to nearly all of class 1
    std::uint8_t cls[512];
    randomBlock(rng, classes, p1, extent, cls);
    expectSameAsBfs(cls, false);
    expectSameAsBfs(cls, true);
  }
}

// A serpentine of class 1 through the whole block in a sea of class 0: one component whose far
// end is hundreds of steps from its first voxel, which the flood must reach.
TEST(BlockComponents, ALongWindingComponentIsOne) {
  std::uint8_t cls[512];
  for (int o = 0; o < 512; ++o) {
    const int x = o >> 6, y = (o >> 3) & 7, z = o & 7;
    // Rows along z on even y, joined at alternate ends; even x slabs, joined at alternate corners.
    const bool row = y % 2 == 0;
    const bool joinY = y % 2 == 1 && z == ((y / 2) % 2 == 0 ? 7 : 0);
    const bool inSlab = x % 2 == 0 && (row || joinY);
    const bool joinX = x % 2 == 1 && y == ((x / 2) % 2 == 0 ? 6 : 0) && z == (x / 2 % 2 == 0 ? 7 : 0);
    cls[o] = inSlab || joinX ? 1 : 0;
  }
  expectSameAsBfs(cls, false);
  expectSameAsBfs(cls, true);
}

TEST(BlockComponents, ComponentsAreNumberedByTheirFirstVoxel) {
  std::uint8_t cls[512];
  for (int o = 0; o < 512; ++o) cls[o] = (o >> 6) < 4 ? 0 : 1;  // two halves across x
  cls[0] = 2;                                                // one voxel of a third class first
  std::uint16_t label[512], first[512];
  ASSERT_EQ(sparse::labelBlockComponents(cls, false, label, first), 3);
  EXPECT_EQ(first[0], 0);
  EXPECT_EQ(first[1], 1);
  EXPECT_EQ(first[2], 256);
  EXPECT_EQ(label[0], 0);
  EXPECT_EQ(label[255], 1);
  EXPECT_EQ(label[511], 2);
}
