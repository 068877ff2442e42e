// The 2D histogram definition as a plain dense single-threaded loop, the baseline that the tree
// version is timed against (and checked equal to) in `ctvdb bench histogram`.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace ctvdb::bench {

struct DenseHistogram {
  double gradientMax = 0.0;
  std::vector<std::uint64_t> counts;  // 256 * 256, index g_bin * 256 + d_bin
};

// voxels: X fastest; vmin/vmax the scan's range.
DenseHistogram denseHistogram2D(const std::vector<float>& voxels, const std::array<std::int64_t, 3>& dims,
                                const std::array<double, 3>& spacing, double vmin, double vmax);

}  // namespace ctvdb::bench
