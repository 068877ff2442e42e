// The distance from a point to the nearest voxel of the outside air (the air regions of a
// labelling that reach the scan's edge): a pore's distance to the part's surface (sparse/pores.h).
//
// Only blocks on the outside air's surface can hold the nearest outside voxel of a point more than
// a block away: from a voxel of a block whose 26 neighbours are all outside air, a step towards the
// point stays in outside air and comes nearer. So those surface blocks (a block with some outside
// voxels, or all outside with a neighbour that is not) go into a k-d tree of their centres
// (nanoflann), searched with a radius that shrinks as blocks are measured: a block whose centre
// is farther than the best distance so far plus its half-diagonal holds no nearer voxel. The
// blocks around the point's own block are measured directly. The result is the minimum over all
// outside voxels, each measured as (voxel - point) * spacing, so it does not depend on the order
// in which blocks are searched.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sparse/feature_size.h"

namespace ctvdb::sparse {

class OutsideDistance {
 public:
  // outsideRegion: per region of `fs`, nonzero for the outside air (candidate_set.h: outsideRegions).
  // Both must outlive this.
  OutsideDistance(const FeatureSize& fs, const std::vector<std::uint8_t>& outsideRegion,
                  const std::array<double, 3>& spacing);
  ~OutsideDistance();
  OutsideDistance(const OutsideDistance&) = delete;
  OutsideDistance& operator=(const OutsideDistance&) = delete;

  // World units from c (index space, inside the scan) to the nearest outside voxel's centre;
  // infinity when the scan has none. Safe to call from several threads.
  double operator()(const std::array<double, 3>& c) const;

  // The blocks in the k-d tree (for the tests and the bench).
  std::size_t surfaceBlocks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctvdb::sparse
