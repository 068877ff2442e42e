// Trilinear density and gradient at any index-space position inside the scan, read through a
// BlockTable. Voxel indices outside the scan are clamped to the border voxel, as everywhere else.
// The gradient at a position is the central difference of trilinear samples one voxel either side
// along each axis, divided by twice the spacing (world units). At integer positions both equal the
// voxel's value and the central-difference gradient of sparse/block_gradient.h exactly.
// One sample gathers the 4x4x4 voxels around the position once and evaluates all 7 samples from it.
// The same rows give the same bits wherever they come from (sparse/sample_window.h holds them too).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "sparse/block_gradient.h"
#include "sparse/block_table.h"

namespace ctvdb::sparse {

struct TrilinearSample {
  double value = 0.0;      // stored units (as read + offset)
  double gradient[3] = {0.0, 0.0, 0.0};  // world units
  double magnitude2 = 0.0;  // squared gradient magnitude
  double magnitude() const { return std::sqrt(magnitude2); }
};

// Two doubles side by side (GCC/Clang vector extension). Its arithmetic is lane by lane IEEE
// arithmetic, the same operations as scalar code on each lane, so the same bits.
using DoublePair = double __attribute__((vector_size(16)));

// Voxels p[0], p[1] as a DoublePair (float and double rows; converting a float is exact).
template <typename T>
inline DoublePair loadPair(const T* p) {
  if constexpr (std::is_same_v<T, double>) {
    DoublePair r;
    std::memcpy(&r, p, sizeof r);
    return r;
  } else {
    using FloatPair = float __attribute__((vector_size(8)));
    FloatPair f;
    std::memcpy(&f, p, sizeof f);
    return __builtin_convertvector(f, DoublePair);
  }
}

// The sample from the 4x4x4 voxels around a position (indices base-1 .. base+2 per axis) at
// fraction f of the cell [base, base+1]^3. rows(i, k) points at the 4 voxels j = 0..3 of (i, k),
// side by side. Along z first: the z-interpolated values zr(i, j) of the rows and their z
// differences; then bilinear in x and y (y inner). A central difference of trilinear samples one
// voxel apart is the trilinear weighting of the voxel differences, which is how it is evaluated.
// Pairs of y neighbours are computed side by side (DoublePair), each lane as scalar code would.
template <typename Rows>
inline TrilinearSample trilinearFromRows(Rows&& rows, const double (&f)[3], const GradientScale& scale) {
  const DoublePair wx0 = {1.0 - f[0], 1.0 - f[0]}, wx1 = {f[0], f[0]};
  const DoublePair wy = {1.0 - f[1], f[1]}, wz0 = {1.0 - f[2], 1.0 - f[2]}, wz1 = {f[2], f[2]};
  auto zAt = [&](int i, int j) { return wz0 * loadPair(rows(i, 1) + j) + wz1 * loadPair(rows(i, 2) + j); };
  // zr(i, 0..1) and zr(i, 2..3) for the inner i = 1, 2; zr(i, 1..2) for every i.
  const DoublePair low[2] = {zAt(1, 0), zAt(2, 0)}, high[2] = {zAt(1, 2), zAt(2, 2)};
  const DoublePair mid[4] = {zAt(0, 1), __builtin_shufflevector(low[0], high[0], 1, 2),
                             __builtin_shufflevector(low[1], high[1], 1, 2), zAt(3, 1)};
  // The z differences of the inner rows (i, j = 1..2).
  auto dzAt = [&](int i) {
    return wz0 * (loadPair(rows(i, 2) + 1) - loadPair(rows(i, 0) + 1)) + wz1 * (loadPair(rows(i, 3) + 1) - loadPair(rows(i, 1) + 1));
  };
  // (wy0 a0 + wy1 a1, wy0 b0 + wy1 b1): the y interpolation of two pairs at once.
  auto alongY = [&](DoublePair a, DoublePair b) {
    const DoublePair p = a * wy, q = b * wy;
    return __builtin_shufflevector(p, q, 0, 2) + __builtin_shufflevector(p, q, 1, 3);
  };
  // Two bilinear values at once: wx0 * (wy0 a00 + wy1 a01) + wx1 * (wy0 a10 + wy1 a11) on each lane,
  // with (a00, a01) from the first row i and (a10, a11) from the second.
  auto bilinear = [&](DoublePair first, DoublePair second) { return wx0 * first + wx1 * second; };
  const DoublePair valueAndX = bilinear(alongY(mid[1], mid[2] - mid[0]), alongY(mid[2], mid[3] - mid[1]));
  const DoublePair yAndZ = bilinear(alongY(high[0] - low[0], dzAt(1)), alongY(high[1] - low[1], dzAt(2)));
  TrilinearSample out;
  out.value = valueAndX[0];
  const double d[3] = {valueAndX[1], yAndZ[0], yAndZ[1]};
  for (int a = 0; a < 3; ++a) out.gradient[a] = scale.exactReciprocal ? d[a] * scale.reciprocal[a] : d[a] / scale.twice[a];
  out.magnitude2 = out.gradient[0] * out.gradient[0] + out.gradient[1] * out.gradient[1] + out.gradient[2] * out.gradient[2];
  return out;
}

template <typename TreeT>
class TrilinearSampler {
 public:
  using Table = BlockTable<TreeT>;
  using ValueT = typename TreeT::ValueType;

  TrilinearSampler(const Table& table, const GradientScale& scale) : table_(table), scale_(scale) {}

  // Position (x, y, z) in index space, each within [0, dim - 1].
  TrilinearSample sample(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    const auto& dims = table_.dims();
    std::int64_t base[3];
    double f[3];
    // Per axis: the four voxel indices base-1 .. base+2 (clamped) as (block slot, local index).
    int slot[3][4], local[3][4];
    std::int64_t blockAt[3][2];  // the (up to) two blocks along each axis
    for (int a = 0; a < 3; ++a) {
      const double fl = std::floor(p[a]);
      base[a] = static_cast<std::int64_t>(fl);
      f[a] = p[a] - fl;
      for (int i = 0; i < 4; ++i) {
        std::int64_t g = base[a] - 1 + i;
        g = g < 0 ? 0 : (g >= dims[a] ? dims[a] - 1 : g);
        const std::int64_t b = blockOf(g);
        if (i == 0) blockAt[a][0] = blockAt[a][1] = b;
        slot[a][i] = b == blockAt[a][0] ? 0 : 1;
        blockAt[a][1] = slot[a][i] ? b : blockAt[a][1];
        local[a][i] = inBlock(g);
      }
    }
    // The up to 2x2x2 blocks involved: a base pointer and an index mask (0 for constant blocks).
    const ValueT* ptr[2][2][2];
    int mask[2][2][2];
    for (int sx = 0; sx < 2; ++sx)
      for (int sy = 0; sy < 2; ++sy)
        for (int sz = 0; sz < 2; ++sz) {
          const auto& e = table_.at(blockAt[0][sx], blockAt[1][sy], blockAt[2][sz]);
          ptr[sx][sy][sz] = e.leaf ? e.leaf->buffer().data() : &e.value;
          mask[sx][sy][sz] = e.leaf ? kLeafVoxels - 1 : 0;
        }
    double v[4][4][4];  // [i][k][j]: the rows along y side by side
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          const int sx = slot[0][i], sy = slot[1][j], sz = slot[2][k];
          const int off = leafOffset(local[0][i], local[1][j], local[2][k]);
          v[i][k][j] = static_cast<double>(ptr[sx][sy][sz][off & mask[sx][sy][sz]]);
        }
    return trilinearFromRows([&](int i, int k) { return v[i][k]; }, f, scale_);
  }

 private:
  const Table& table_;
  GradientScale scale_;
};

}  // namespace ctvdb::sparse
