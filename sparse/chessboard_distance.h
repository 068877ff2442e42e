// Each block's chessboard (Chebyshev) distance, in blocks, to the nearest block of a set: the
// first ring of blocks around it (the shell of the cube of side 2R + 1) that can hold one. Two
// raster passes over the block grid with the 26-neighbourhood split into the 13 neighbours before
// and the 13 after (the chamfer with unit weights, exact for this metric), saturated at 255.
// No OpenVDB here.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace ctvdb::sparse {

constexpr int kChessboardFar = 255;  // "255 blocks or more", and the distance where the set is empty

// `in`: nonzero for the blocks of the set, x fastest over nb[0] x nb[1] x nb[2] blocks.
inline std::vector<std::uint8_t> chessboardDistance(const std::vector<std::uint8_t>& in, const std::array<std::int64_t, 3>& nb) {
  std::vector<std::uint8_t> d(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) d[i] = in[i] ? 0 : kChessboardFar;
  // One pass: from each block, the neighbours already visited in this pass's order (sign -1: the
  // 13 before in z, y, x order; +1: the 13 after).
  const auto pass = [&](int sign) {
    const std::int64_t z0 = sign < 0 ? 0 : nb[2] - 1, y0 = sign < 0 ? 0 : nb[1] - 1, x0 = sign < 0 ? 0 : nb[0] - 1;
    for (std::int64_t bz = z0; bz >= 0 && bz < nb[2]; bz -= sign)
      for (std::int64_t by = y0; by >= 0 && by < nb[1]; by -= sign)
        for (std::int64_t bx = x0; bx >= 0 && bx < nb[0]; bx -= sign) {
          std::uint8_t& here = d[static_cast<std::size_t>((bz * nb[1] + by) * nb[0] + bx)];
          if (here == 0) continue;
          int best = here;
          for (int dz = -1; dz <= 0; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                // Before in z, y, x order: dz < 0, or dz == 0 and (dy < 0, or dy == 0 and dx < 0).
                if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0))) continue;
                const std::int64_t qx = bx + sign * -dx, qy = by + sign * -dy, qz = bz + sign * -dz;
                if (qx < 0 || qy < 0 || qz < 0 || qx >= nb[0] || qy >= nb[1] || qz >= nb[2]) continue;
                best = std::min(best, d[static_cast<std::size_t>((qz * nb[1] + qy) * nb[0] + qx)] + 1);
              }
          here = static_cast<std::uint8_t>(std::min(best, kChessboardFar));
        }
  };
  pass(-1);
  pass(+1);
  return d;
}

}  // namespace ctvdb::sparse
