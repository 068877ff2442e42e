// The Chebyshev (chessboard, 26-neighbour step) distance from a set of voxels inside a box, up
// to a small cap: each voxel's distance to the nearest voxel of the set, or kBoxFar beyond the cap.
// In a box with nothing in the way, the 26-neighbour breadth-first distance is the L-infinity
// distance, min over the set of max(|dx|, |dy|, |dz|), and that is separable: along x, then y,
// then z, each voxel takes min over |d| <= cap of max(|d|, the last pass's value d voxels away),
// neighbours outside the box left out. Each pass is a few byte-wise min/max sweeps over rows,
// which the compiler vectorizes (a breadth-first search tests 26 neighbours of every voxel it
// reaches, with a branch each). No OpenVDB here.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace ctvdb::sparse {

constexpr std::uint8_t kBoxFar = 0xFF;

namespace box_chebyshev_detail {

// dst = src, then for d = 1 .. cap: dst[p] = min(dst[p], max(d, src[p -+ d * stride])) where the
// neighbour lies in the box: along an axis of `extent` voxels whose index is (p / stride) % extent.
inline void pass(const std::vector<std::uint8_t>& src, std::vector<std::uint8_t>& dst, std::int64_t stride,
                 std::int64_t extent, int cap) {
  const std::int64_t n = static_cast<std::int64_t>(src.size());
  dst = src;
  const std::int64_t span = stride * extent;  // one run of the axis, repeated n / span times
  for (std::int64_t run = 0; run < n; run += span)
    for (int d = 1; d <= cap && d < extent; ++d) {
      const std::uint8_t step = static_cast<std::uint8_t>(d);
      const std::int64_t shift = d * stride;
      // Voxels from index d on along the axis take the one d before; those up to extent - 1 - d the one d after.
      std::uint8_t* out = dst.data() + run;
      const std::uint8_t* in = src.data() + run;
      for (std::int64_t i = shift; i < span; ++i) out[i] = std::min(out[i], std::max(step, in[i - shift]));
      for (std::int64_t i = 0; i + shift < span; ++i) out[i] = std::min(out[i], std::max(step, in[i + shift]));
    }
}

}  // namespace box_chebyshev_detail

// size: the box's voxels along x, y, z (x fastest); from: indices of the set's voxels in it.
inline std::vector<std::uint8_t> boxChebyshevDistance(const std::array<std::int64_t, 3>& size,
                                                      const std::vector<std::int64_t>& from, int cap) {
  std::vector<std::uint8_t> a(static_cast<std::size_t>(size[0] * size[1] * size[2]), kBoxFar), b;
  for (const std::int64_t i : from) a[static_cast<std::size_t>(i)] = 0;
  box_chebyshev_detail::pass(a, b, 1, size[0], cap);
  box_chebyshev_detail::pass(b, a, size[0], size[1], cap);
  box_chebyshev_detail::pass(a, b, size[0] * size[1], size[2], cap);
  return b;
}

}  // namespace ctvdb::sparse
