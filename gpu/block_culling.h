// Which 8^3 blocks the transfer function makes visible (thesis §2.4, §3.3.1): a 1D summed-area
// table of the TF's opacity, queried with each block's min and max. No GL here.
//
// The table counts the lookup-table entries with non-zero opacity, so a query is an exact
// integer difference. A block is active when any entry its value range touches is visible —
// including the entries a linear lookup interpolates with. The range is over what the mode's
// samples in the block read: for a trilinear sample, the block's voxels and the first layer of
// its upper neighbours (gpu/sample_support.h); for a pre-integrated segment, which reaches back
// a step, a voxel more on every side at a step of a voxel at most, else the block and its 26
// neighbours. Iso mode: a block is active when the max of its range reaches the iso value (a ray
// starting inside material hits at once).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "sparse/leaf_stats.h"

namespace ctvdb::gpu {

class OpacitySat1D {
 public:
  // alpha: the TF lookup table's opacities, entry i at normalized density i / (n - 1).
  explicit OpacitySat1D(const std::vector<float>& alpha);
  // Any non-zero opacity for normalized densities in [tMin, tMax]?
  bool anyVisible(double tMin, double tMax) const;

 private:
  std::vector<std::uint32_t> sum_;  // sum_[i] = entries < i with alpha > 0
};

// Per block, the min of `lo` and the max of `hi` over the block and its 26 neighbours (clamped at
// the scan's border), in place; separable along each axis.
void dilateOverNeighbours(const sparse::LeafStats& stats, std::vector<float>* lo, std::vector<float>* hi);

// Per block, the max of `values` (LeafStats order) over the block and its 7 upper neighbours (+x,
// +y, +z and their combinations, clamped at the scan's border): every block whose voxels a
// trilinear sample in the block blends.
std::vector<float> upperNeighbourMax(const sparse::LeafStats& stats, std::vector<float> values);

// Per block (LeafStats order), a range of values as read.
struct BlockRanges {
  std::vector<float> lo, hi;
};

// The range of each block and its 26 neighbours: what a pre-integrated segment of a sample in
// the block can read (a step back, into any neighbour).
BlockRanges neighbourhoodRanges(const sparse::LeafStats& stats);

// Per block (LeafStats order): 1 if active. vmin/vmax: the scan's value range.
std::vector<std::uint8_t> activeBlocks(const BlockRanges& ranges, const OpacitySat1D& sat, double vmin, double vmax);
std::vector<std::uint8_t> activeBlocksIso(const BlockRanges& ranges, double isoValue);

}  // namespace ctvdb::gpu
