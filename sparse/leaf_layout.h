// The 8^3 leaf, the thesis's skip block, as sparse/ code spells it: a voxel's block is its index
// >> 3, its place in the block index & 7, and a leaf's 512 voxels are stored x slowest, z fastest
// ((x << 6) | (y << 3) | z). sparse/grid_types.h checks that OpenVDB's leaves of the scan's trees
// are exactly this (static_assert); code that writes the shifts and masks out asserts
// kLeafLog2 == 3 where it does. Index arithmetic is checked in debug builds only (assert).
// No OpenVDB here.
#pragma once
#include <cassert>
#include <cstdint>

namespace ctvdb::sparse {

constexpr int kLeafLog2 = 3;
constexpr int kLeafDim = 1 << kLeafLog2;                       // 8 voxels a side
constexpr int kLeafVoxels = kLeafDim * kLeafDim * kLeafDim;    // 512
static_assert(kLeafDim == 8 && kLeafVoxels == 512, "the thesis's skip blocks are 8^3");

// The offset of local voxel (x, y, z), each in [0, 8), in a leaf's buffer.
constexpr int leafOffset(int x, int y, int z) {
  assert(x >= 0 && x < kLeafDim && y >= 0 && y < kLeafDim && z >= 0 && z < kLeafDim);
  return (x << (2 * kLeafLog2)) | (y << kLeafLog2) | z;
}

// The block holding voxel index i along one axis, and i's place inside it.
constexpr std::int64_t blockOf(std::int64_t i) { return i >> kLeafLog2; }
constexpr int inBlock(std::int64_t i) { return static_cast<int>(i & (kLeafDim - 1)); }

// The voxels of a block along one axis that lie inside a scan of `dim` voxels: 1..8.
constexpr int blockExtent(std::int64_t block, std::int64_t dim) {
  assert(block >= 0 && block * kLeafDim < dim);
  const std::int64_t left = dim - block * kLeafDim;
  return static_cast<int>(left < kLeafDim ? left : kLeafDim);
}

}  // namespace ctvdb::sparse
