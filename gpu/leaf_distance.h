// Empty-space skipping in larger steps (occupancy_skip.glsl): per leaf, the chessboard (L-inf)
// distance in leaves to the nearest active leaf. A ray in an empty leaf at distance D crosses only
// empty leaves until it leaves the cube of 2D - 1 leaves centred on that leaf, so it steps to
// that cube's exit instead of to its own leaf's. CPU only, no GL.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace ctvdb::gpu {

// The largest distance kept: 15 leaves (120 voxels) a step at most.
constexpr int kMaxLeafDistance = 15;

// `active` holds one byte a leaf (x fastest, then y, then z), non-zero where the leaf is active.
// The result: 0 for an active leaf, else min(distance, kMaxLeafDistance); leaves outside the
// grid count as empty, so a grid with no active leaf is kMaxLeafDistance throughout.
// Separable: along x, then the min over y of max(|dy|, that), then the same over z (max
// distributes over min), each row or column on its own (tbb), so the result does not depend on
// the thread count.
std::vector<std::uint8_t> chessboardLeafDistance(const std::vector<std::uint8_t>& active,
                                                 const std::array<int, 3>& leaves);

}  // namespace ctvdb::gpu
