// Central-difference gradients over one 8^3 block, with a one-voxel apron gathered from the six
// face neighbours. Indices outside the scan are clamped to the border voxel, and each component
// is divided by twice the spacing (world units), exactly as the histogram definition says:
//   g = |((v[x+1]-v[x-1])/(2 sx), (v[y+1]-v[y-1])/(2 sy), (v[z+1]-v[z-1])/(2 sz))|
#pragma once
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "sparse/block_table.h"

namespace ctvdb::sparse {

// Divides by 2*spacing. Where 2*spacing is a power of two the division is a multiplication by its
// reciprocal, which gives the same bits and is faster.
struct GradientScale {
  explicit GradientScale(const std::array<double, 3>& spacing) {
    exactReciprocal = true;
    for (int a = 0; a < 3; ++a) {
      twice[a] = 2.0 * spacing[a];
      reciprocal[a] = 1.0 / twice[a];
      int e = 0;
      if (std::frexp(twice[a], &e) != 0.5) exactReciprocal = false;
    }
  }
  double twice[3];
  double reciprocal[3];
  bool exactReciprocal;
};

// |grad v|^2 from the central differences d = v(+1) - v(-1) along x, y and z: each scaled by
// 1 / (2 spacing), as a product where kExact (GradientScale::exactReciprocal), else a division.
// Callers pass a local copy of the scale, so that its factors stay in registers in their loops.
template <bool kExact>
inline double squaredGradient(const GradientScale& s, double dx, double dy, double dz) {
  if constexpr (kExact) {
    dx *= s.reciprocal[0];
    dy *= s.reciprocal[1];
    dz *= s.reciprocal[2];
  } else {
    dx /= s.twice[0];
    dy /= s.twice[1];
    dz /= s.twice[2];
  }
  return dx * dx + dy * dy + dz * dz;
}

static_assert(kLeafLog2 == 3, "the face copies below index 8^3 leaves as (x << 6) | (y << 3) | z");

// The block's voxels in a 10^3 array (x slowest, z fastest, like a leaf), apron included.
template <typename W>
struct PaddedBlock {
  static constexpr int kSide = 10;
  static int at(int x, int y, int z) { return (x * kSide + y) * kSide + z; }
  W v[kSide * kSide * kSide];
  int extent[3];  // in-scan voxels of the block along each axis, 1..8
};

// Maps padded coordinate a in [0, extent+1] along one axis to (neighbour block offset, local index).
inline void apronSource(std::int64_t blockOrigin, int a, std::int64_t dim, int* blockOffset, int* local) {
  std::int64_t g = blockOrigin + a - 1;
  g = std::clamp<std::int64_t>(g, 0, dim - 1);
  *blockOffset = static_cast<int>(blockOf(g) - blockOf(blockOrigin));
  *local = inBlock(g);
  assert(*blockOffset >= -1 && *blockOffset <= 1);
}

// Copies an ni x nj face of the apron from `e` (a leaf or a constant) into the padded block.
template <typename EntryT, typename W, typename SrcIndex, typename DstIndex>
inline void copyFace(const EntryT& e, int ni, int nj, SrcIndex src, DstIndex dst, PaddedBlock<W>& p) {
  if (e.leaf) {
    const auto* data = e.leaf->buffer().data();
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j) p.v[dst(i, j)] = static_cast<W>(data[src(i, j)]);
  } else {
    const W c = static_cast<W>(e.value);
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j) p.v[dst(i, j)] = c;
  }
}

// A run of 8 voxels of a block entry (a leaf's values from `first`, kStride apart, or the
// constant) into the padded block from `dst`, kDstStride apart. Compile-time strides, so the
// compiler unrolls the run and vectorizes the contiguous ones.
template <int kStride, int kDstStride, typename EntryT, typename W>
inline void copyRun8(const EntryT& e, int first, W* dst) {
  if (e.leaf) {
    const auto* data = e.leaf->buffer().data() + first;
    for (int k = 0; k < 8; ++k) dst[k * kDstStride] = static_cast<W>(data[k * kStride]);
  } else {
    const W c = static_cast<W>(e.value);
    for (int k = 0; k < 8; ++k) dst[k * kDstStride] = c;
  }
}

// gatherPadded for a full block whose six face neighbours are inside the scan (most blocks): no
// clamping, every loop eight long, so the compiler unrolls and vectorizes them.
template <typename TreeT, typename W>
void gatherInterior(const BlockTable<TreeT>& table, std::int64_t bx, std::int64_t by, std::int64_t bz, PaddedBlock<W>& p) {
  using P = PaddedBlock<W>;
  p.extent[0] = p.extent[1] = p.extent[2] = 8;
  const auto& self = table.at(bx, by, bz);
  if (self.leaf) {  // the block itself: 64 runs of 8 along z, one branch
    const auto* data = self.leaf->buffer().data();
    for (int xy = 0; xy < 64; ++xy) {
      W* dst = &p.v[P::at((xy >> 3) + 1, (xy & 7) + 1, 1)];
      const auto* src = data + (xy << 3);
      for (int z = 0; z < 8; ++z) dst[z] = static_cast<W>(src[z]);
    }
  } else {
    for (int xy = 0; xy < 64; ++xy) copyRun8<1, 1>(self, 0, &p.v[P::at((xy >> 3) + 1, (xy & 7) + 1, 1)]);
  }
  const auto &xm = table.at(bx - 1, by, bz), &xp = table.at(bx + 1, by, bz);
  const auto &ym = table.at(bx, by - 1, bz), &yp = table.at(bx, by + 1, bz);
  const auto &zm = table.at(bx, by, bz - 1), &zp = table.at(bx, by, bz + 1);
  for (int i = 0; i < 8; ++i) {
    copyRun8<1, 1>(xm, (7 << 6) | (i << 3), &p.v[P::at(0, i + 1, 1)]);  // x faces: rows of z
    copyRun8<1, 1>(xp, i << 3, &p.v[P::at(9, i + 1, 1)]);
    copyRun8<1, 1>(ym, (i << 6) | (7 << 3), &p.v[P::at(i + 1, 0, 1)]);  // y faces: rows of z
    copyRun8<1, 1>(yp, i << 6, &p.v[P::at(i + 1, 9, 1)]);
    copyRun8<8, P::kSide>(zm, (i << 6) | 7, &p.v[P::at(i + 1, 1, 0)]);  // z faces: columns of y
    copyRun8<8, P::kSide>(zp, i << 6, &p.v[P::at(i + 1, 1, 9)]);
  }
}

template <typename TreeT, typename W>
void gatherPadded(const BlockTable<TreeT>& table, std::int64_t bx, std::int64_t by, std::int64_t bz, PaddedBlock<W>& p) {
  const std::int64_t b[3] = {bx, by, bz};
  const auto& dims = table.dims();
  const auto& nb = table.blocks();
  if (bx > 0 && by > 0 && bz > 0 && bx + 1 < nb[0] && by + 1 < nb[1] && bz + 1 < nb[2] && (bx + 1) * 8 <= dims[0] &&
      (by + 1) * 8 <= dims[1] && (bz + 1) * 8 <= dims[2])
    return gatherInterior(table, bx, by, bz, p);
  for (int a = 0; a < 3; ++a) p.extent[a] = static_cast<int>(std::min<std::int64_t>(8, dims[a] - b[a] * 8));
  const int wx = p.extent[0], wy = p.extent[1], wz = p.extent[2];
  const auto& self = table.at(bx, by, bz);
  if (self.leaf) {
    const auto* data = self.leaf->buffer().data();
    for (int x = 0; x < wx; ++x)
      for (int y = 0; y < wy; ++y) {
        W* dst = &p.v[PaddedBlock<W>::at(x + 1, y + 1, 1)];
        const auto* src = data + ((x << 6) | (y << 3));
        for (int z = 0; z < wz; ++z) dst[z] = static_cast<W>(src[z]);
      }
  } else {
    const W c = static_cast<W>(self.value);
    for (int x = 0; x < wx; ++x)
      for (int y = 0; y < wy; ++y)
        for (int z = 0; z < wz; ++z) p.v[PaddedBlock<W>::at(x + 1, y + 1, z + 1)] = c;
  }
  // The six faces of the apron, each from one neighbour entry (or from this block, clamped).
  for (int side = 0; side < 2; ++side) {
    int off = 0, local = 0;
    // x faces: contiguous in z in both the leaf and the padded block.
    const int ax = side == 0 ? 0 : wx + 1;
    apronSource(bx * 8, ax, dims[0], &off, &local);
    copyFace(table.at(bx + off, by, bz), wy, wz, [&](int i, int j) { return (local << 6) | (i << 3) | j; },
             [&](int i, int j) { return PaddedBlock<W>::at(ax, i + 1, j + 1); }, p);
    const int ay = side == 0 ? 0 : wy + 1;
    apronSource(by * 8, ay, dims[1], &off, &local);
    copyFace(table.at(bx, by + off, bz), wx, wz, [&](int i, int j) { return (i << 6) | (local << 3) | j; },
             [&](int i, int j) { return PaddedBlock<W>::at(i + 1, ay, j + 1); }, p);
    const int az = side == 0 ? 0 : wz + 1;
    apronSource(bz * 8, az, dims[2], &off, &local);
    copyFace(table.at(bx, by, bz + off), wx, wy, [&](int i, int j) { return (i << 6) | (j << 3) | local; },
             [&](int i, int j) { return PaddedBlock<W>::at(i + 1, j + 1, az); }, p);
  }
}

// True when the block and its six face neighbours (those inside the scan) hold one constant
// value, so every gradient in the block is exactly zero.
template <typename TreeT>
bool isFlatBlock(const BlockTable<TreeT>& table, std::int64_t bx, std::int64_t by, std::int64_t bz) {
  const auto& self = table.at(bx, by, bz);
  if (self.leaf) return false;
  const std::int64_t n[6][3] = {{bx - 1, by, bz}, {bx + 1, by, bz}, {bx, by - 1, bz},
                                {bx, by + 1, bz}, {bx, by, bz - 1}, {bx, by, bz + 1}};
  for (const auto& c : n) {
    if (!table.inside(c[0], c[1], c[2])) continue;
    const auto& e = table.at(c[0], c[1], c[2]);
    if (e.leaf || !(e.value == self.value)) return false;
  }
  return true;
}

template <typename T>
using GatherType = std::conditional_t<std::is_integral_v<T>, std::int32_t, double>;

namespace detail {

// The z rows of a gathered block: each voxel's value and gradient magnitude, kZ (8) or ez voxels
// a row. The same arithmetic as visitBlockGradients, written so that the compiler vectorizes it.
template <bool kExactReciprocal, int kZ, typename W>
int gradientRows(const PaddedBlock<W>& p, const GradientScale& scale, int ez, W* values, double* g) {
  constexpr int sx = PaddedBlock<W>::kSide * PaddedBlock<W>::kSide, sy = PaddedBlock<W>::kSide;
  if constexpr (kZ > 0) ez = kZ;
  const GradientScale s = scale;
  int n = 0;
  for (int x = 1; x <= p.extent[0]; ++x)
    for (int y = 1; y <= p.extent[1]; ++y) {
      const W* c = &p.v[PaddedBlock<W>::at(x, y, 0)];
      for (int z = 1; z <= ez; ++z) {
        values[n + z - 1] = c[z];
        g[n + z - 1] = std::sqrt(squaredGradient<kExactReciprocal>(s, static_cast<double>(c[z + sx] - c[z - sx]),
                                                                   static_cast<double>(c[z + sy] - c[z - sy]),
                                                                   static_cast<double>(c[z + 1] - c[z - 1])));
      }
      n += ez;
    }
  return n;
}

}  // namespace detail

// The values and gradient magnitudes of a gathered block's voxels inside the scan, in the order
// visitBlockGradients visits them (x slowest, z fastest), bit for bit the same; returns the count.
template <typename W>
int blockGradientMagnitudes(const PaddedBlock<W>& p, const GradientScale& scale, W* values, double* g) {
  const bool full = p.extent[2] == 8;
  if (scale.exactReciprocal)
    return full ? detail::gradientRows<true, 8>(p, scale, 8, values, g) : detail::gradientRows<true, 0>(p, scale, p.extent[2], values, g);
  return full ? detail::gradientRows<false, 8>(p, scale, 8, values, g) : detail::gradientRows<false, 0>(p, scale, p.extent[2], values, g);
}

// Visits block (bx,by,bz): onFlat(value, voxelCount) when the block is flat, otherwise
// onVoxel(value, gradientMagnitude) for each of its voxels inside the scan.
template <typename TreeT, typename FlatFn, typename VoxelFn>
void visitBlockGradients(const BlockTable<TreeT>& table, std::int64_t bx, std::int64_t by, std::int64_t bz,
                         const GradientScale& scale, PaddedBlock<GatherType<typename TreeT::ValueType>>& p,
                         FlatFn&& onFlat, VoxelFn&& onVoxel) {
  using W = GatherType<typename TreeT::ValueType>;
  if (isFlatBlock(table, bx, by, bz)) {
    const auto& dims = table.dims();
    const std::int64_t count = std::min<std::int64_t>(8, dims[0] - bx * 8) * std::min<std::int64_t>(8, dims[1] - by * 8) *
                               std::min<std::int64_t>(8, dims[2] - bz * 8);
    onFlat(table.at(bx, by, bz).value, count);
    return;
  }
  gatherPadded(table, bx, by, bz, p);
  constexpr int sx = PaddedBlock<W>::kSide * PaddedBlock<W>::kSide, sy = PaddedBlock<W>::kSide;
  const GradientScale s = scale;
  auto run = [&](auto exact) {
    for (int x = 1; x <= p.extent[0]; ++x)
      for (int y = 1; y <= p.extent[1]; ++y) {
        const W* c = &p.v[PaddedBlock<W>::at(x, y, 0)];
        for (int z = 1; z <= p.extent[2]; ++z)
          onVoxel(c[z], std::sqrt(squaredGradient<decltype(exact)::value>(s, static_cast<double>(c[z + sx] - c[z - sx]),
                                                                          static_cast<double>(c[z + sy] - c[z - sy]),
                                                                          static_cast<double>(c[z + 1] - c[z - 1]))));
      }
  };
  if (scale.exactReciprocal) run(std::true_type{});
  else run(std::false_type{});
}

}  // namespace ctvdb::sparse
