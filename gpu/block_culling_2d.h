// Block culling for the 2D transfer function (thesis §3.3.1): a 2D summed-area table of the LUT's
// opacity, queried with each block's density range and gradient-magnitude range [0, max]. No GL.
//
// As in 1D (gpu/block_culling.h) the table counts the LUT entries with alpha > 0 (uint32, so a
// query is an exact integer difference of four lookups: f(max,max) - f(min,max) - f(max,min) +
// f(min,min)). Bins are sparse/histogram.h's d_bin (over the scan's [vmin, vmax]) and g_bin (over
// [0, LeafStats::gradientMax]). A block is active when an entry in its bin rectangle is visible:
// the density range and the max gradient of the voxels its samples blend (the central-difference
// gradient of a trilinear sample is the trilinear blend of the voxels' gradients, so its magnitude
// is at most their max), widened by one bin on each side for the entries a linear LUT lookup
// blends in (this holds both for texel centres at bin centres and for entry i at t = i / 255).
#pragma once
#include <cstdint>
#include <vector>

#include "gpu/block_culling.h"
#include "sparse/leaf_stats.h"

namespace ctvdb::gpu {

class OpacitySat2D {
 public:
  // alpha: width * height opacities, index y * width + x (x: the density bin, y: the gradient bin,
  // as TransferFunction2D::lookupTable's alpha).
  explicit OpacitySat2D(const std::vector<float>& alpha, int width = 256, int height = 256);
  // Any entry with alpha > 0 in bins [x0, x1] x [y0, y1] (inclusive; clamped to the table,
  // swapped when reversed)?
  bool anyVisible(int x0, int x1, int y0, int y1) const;
  // The number of such entries.
  std::uint32_t count(int x0, int x1, int y0, int y1) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::uint32_t f(int x, int y) const { return sum_[static_cast<std::size_t>(y) * (width_ + 1) + x]; }
  int width_, height_;
  std::vector<std::uint32_t> sum_;  // (width+1) x (height+1): f(x, y) = entries with x' < x, y' < y visible
};

// The alpha channel of a 2D LUT (TransferFunction2D::lookupTable()), for OpacitySat2D.
template <typename Lut>
std::vector<float> lutAlpha(const Lut& lut) {
  std::vector<float> a;
  a.reserve(lut.size());
  for (const auto& e : lut) a.push_back(e[3]);
  return a;
}

// Per block (LeafStats order): 1 if active, for the density x gradient-magnitude mode, with each
// block's density range and largest gradient magnitude given. vmin/vmax: the scan's value range;
// the gradient axis is [0, stats.gradientMax]. The raycaster passes the samples' support
// (gpu/sample_support.h) and the max gradient over the block and its upper neighbours
// (upperNeighbourMax): a sample's gradient blends the voxel gradients of its trilinear corners.
std::vector<std::uint8_t> activeBlocksGm(const sparse::LeafStats& stats, const BlockRanges& density,
                                         const std::vector<float>& gradientHi, const OpacitySat2D& sat,
                                         double vmin, double vmax);
// The same over each block and its 26 neighbours (both ranges).
std::vector<std::uint8_t> activeBlocksGm(const sparse::LeafStats& stats, const OpacitySat2D& sat, double vmin,
                                         double vmax);

}  // namespace ctvdb::gpu
