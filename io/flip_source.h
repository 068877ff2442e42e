// A SliceSource with some of its axes reversed: what a MetaImage TransformMatrix (or another
// header's direction) that flips axes means for an axis-aligned grid. Voxel j along a flipped
// axis is voxel n-1-j of the file, and the origin moves to the far end, so every voxel keeps its
// world position (ITK's and 3D Slicer's reading of the matrix). A flipped z reads the slices in
// reverse order, one at a time.
#pragma once
#include <array>

#include "io/slice_source.h"

namespace ctvdb::io {

// `source` itself when no axis is flipped.
SliceSourcePtr flipAxes(SliceSourcePtr source, std::array<bool, 3> flip);

}  // namespace ctvdb::io
