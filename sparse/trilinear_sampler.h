// Trilinear density and gradient at any index-space position inside the scan, read through a
// BlockTable. Voxel indices outside the scan are clamped to the border voxel, as everywhere else.
// The gradient at a position is the central difference of trilinear samples one voxel either side
// along each axis, divided by twice the spacing (world units). At integer positions both equal the
// voxel's value and the central-difference gradient of sparse/block_gradient.h exactly.
// One sample gathers the 4x4x4 voxels around the position once and evaluates all 7 samples from it.
#pragma once
#include <cmath>
#include <cstdint>

#include "sparse/block_gradient.h"
#include "sparse/block_table.h"

namespace ctvdb::sparse {

struct TrilinearSample {
  double value = 0.0;      // stored units (as read + offset)
  double gradient[3] = {0.0, 0.0, 0.0};  // world units
  double magnitude2 = 0.0;  // squared gradient magnitude
  double magnitude() const { return std::sqrt(magnitude2); }
};

// The sample from the 4x4x4 voxels v(i, j, k) (index base-1 .. base+2 per axis) at fraction f of
// the cell [base, base+1]^3. A central difference of trilinear samples one voxel apart is the
// trilinear weighting of the voxel differences, which is how it is evaluated here.
template <typename V>
inline TrilinearSample trilinearFromCube(V&& v, const double (&f)[3], const GradientScale& scale) {
  const double wx0 = 1.0 - f[0], wx1 = f[0], wy0 = 1.0 - f[1], wy1 = f[1], wz0 = 1.0 - f[2], wz1 = f[2];
  // Along z first: z-interpolated values of the rows (i, j), and their z differences.
  double zr[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if ((i == 1 || i == 2) || (j == 1 || j == 2)) zr[i][j] = wz0 * v(i, j, 1) + wz1 * v(i, j, 2);
  double dz[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      dz[i][j] = wz0 * (v(i + 1, j + 1, 2) - v(i + 1, j + 1, 0)) + wz1 * (v(i + 1, j + 1, 3) - v(i + 1, j + 1, 1));
  auto bilinear = [&](double a00, double a01, double a10, double a11) {
    return wx0 * (wy0 * a00 + wy1 * a01) + wx1 * (wy0 * a10 + wy1 * a11);
  };
  TrilinearSample out;
  out.value = bilinear(zr[1][1], zr[1][2], zr[2][1], zr[2][2]);
  const double d[3] = {
      bilinear(zr[2][1] - zr[0][1], zr[2][2] - zr[0][2], zr[3][1] - zr[1][1], zr[3][2] - zr[1][2]),
      bilinear(zr[1][2] - zr[1][0], zr[1][3] - zr[1][1], zr[2][2] - zr[2][0], zr[2][3] - zr[2][1]),
      bilinear(dz[0][0], dz[0][1], dz[1][0], dz[1][1])};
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
    double v[4][4][4];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          const int sx = slot[0][i], sy = slot[1][j], sz = slot[2][k];
          const int off = leafOffset(local[0][i], local[1][j], local[2][k]);
          v[i][j][k] = static_cast<double>(ptr[sx][sy][sz][off & mask[sx][sy][sz]]);
        }
    return trilinearFromCube([&](int i, int j, int k) { return v[i][j][k]; }, f, scale_);
  }

 private:
  const Table& table_;
  GradientScale scale_;
};

}  // namespace ctvdb::sparse
