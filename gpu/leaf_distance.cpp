#include "gpu/leaf_distance.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace ctvdb::gpu {
namespace {

constexpr int kCap = kMaxLeafDistance;

// Distance along one row of n leaves (stride apart) to its nearest active leaf, capped.
void rowDistance(const std::uint8_t* active, std::uint8_t* out, int n, std::int64_t stride) {
  int last = -kCap;  // the last active leaf seen, going forward
  for (int i = 0; i < n; ++i) {
    if (active[i * stride]) last = i;
    out[i * stride] = static_cast<std::uint8_t>(std::min(kCap, i - last));
  }
  last = n - 1 + kCap;  // going back
  for (int i = n - 1; i >= 0; --i) {
    if (active[i * stride]) last = i;
    out[i * stride] = static_cast<std::uint8_t>(std::min<int>(out[i * stride], std::min(kCap, last - i)));
  }
}

// out[i] = min over |d| < kCap of max(|d|, in[i + d]), along one column of n (stride apart).
void columnMinMax(const std::uint8_t* in, std::uint8_t* out, int n, std::int64_t stride) {
  for (int i = 0; i < n; ++i) {
    int best = in[i * stride];
    for (int d = 1; d < best && d < kCap; ++d) {  // a farther leaf cannot beat best once d >= best
      if (i - d >= 0) best = std::min(best, std::max<int>(d, in[(i - d) * stride]));
      if (i + d < n) best = std::min(best, std::max<int>(d, in[(i + d) * stride]));
    }
    out[i * stride] = static_cast<std::uint8_t>(best);
  }
}

}  // namespace

std::vector<std::uint8_t> chessboardLeafDistance(const std::vector<std::uint8_t>& active,
                                                 const std::array<int, 3>& leaves) {
  const int nx = leaves[0], ny = leaves[1], nz = leaves[2];
  const std::int64_t sliceLeaves = std::int64_t(nx) * ny;
  if (nx < 0 || ny < 0 || nz < 0 || active.size() != static_cast<std::size_t>(sliceLeaves * nz))
    throw std::invalid_argument("active leaves do not match the leaf grid");
  std::vector<std::uint8_t> alongX(active.size()), alongY(active.size()), out(active.size());
  tbb::parallel_for(0, nz, [&](int z) {
    for (int y = 0; y < ny; ++y) {
      const std::int64_t row = z * sliceLeaves + std::int64_t(y) * nx;
      rowDistance(active.data() + row, alongX.data() + row, nx, 1);
    }
    for (int x = 0; x < nx; ++x) {
      const std::int64_t column = z * sliceLeaves + x;
      columnMinMax(alongX.data() + column, alongY.data() + column, ny, nx);
    }
  });
  tbb::parallel_for(0, ny, [&](int y) {
    for (int x = 0; x < nx; ++x) {
      const std::int64_t column = std::int64_t(y) * nx + x;
      columnMinMax(alongY.data() + column, out.data() + column, nz, sliceLeaves);
    }
  });
  return out;
}

}  // namespace ctvdb::gpu
