// The bit-packed voxel labels of a feature-size block (sparse/block_labels.h): every width from
// 1 to 16 bits gives back exactly the labels it was given, and takes the memory of its width.
#include "sparse/block_labels.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

using ctvdb::sparse::BlockLabels;

TEST(BlockLabels, AnEmptyBlockHoldsNoLabels) {
  const BlockLabels none;
  EXPECT_FALSE(none);
  EXPECT_EQ(none.bytes(), 0);
  EXPECT_EQ(none.bitsPerVoxel(), 0);
}

TEST(BlockLabels, WidthIsTheNarrowestPowerOfTwoThatHoldsTheCount) {
  const int expected[][2] = {{1, 1},  {2, 1},  {3, 2},   {4, 2},   {5, 4},   {16, 4},
                             {17, 8}, {256, 8}, {257, 16}, {400, 16}, {512, 16}};
  for (const auto& [count, bits] : expected) {
    std::uint16_t labels[512] = {};
    labels[511] = static_cast<std::uint16_t>(count - 1);
    const BlockLabels packed(labels, count);
    EXPECT_EQ(packed.bitsPerVoxel(), bits) << count << " regions";
    EXPECT_EQ(packed.bytes(), 512 * bits / 8) << count << " regions";
  }
}

TEST(BlockLabels, GivesBackEveryLabelForEveryCount) {
  std::mt19937 rng(7);
  for (int count = 1; count <= 512; ++count) {
    std::uniform_int_distribution<int> pick(0, count - 1);
    std::uint16_t labels[512];
    for (auto& l : labels) l = static_cast<std::uint16_t>(pick(rng));
    labels[count % 512] = static_cast<std::uint16_t>(count - 1);  // the largest label, somewhere
    const BlockLabels packed(labels, count);
    ASSERT_TRUE(packed);
    for (int o = 0; o < 512; ++o) ASSERT_EQ(packed[o], labels[o]) << "voxel " << o << " of a block of " << count;
  }
}
