// North Star Imaging (efX-CT) reconstructions: an .nsihdr text header of <Tag> value lines and
// the volume in one or more .nsidat files beside it, raw samples, X fastest, each file a run of
// whole slices (<NbSlices> each, in the order the header lists them).
//
// <Voxels> gives the size as "Y Z X"-ordered numbers in NSI's axes, which map to the file's axes
// as (second = slices, third = fastest, first = rows), as DREAM3D's reader reads them; <Min> and
// <Max> under <Location> give the volume's world box in the same order, so the spacing is
// (Max - Min) / Voxels and the origin the centre of the first voxel. <Bit Depth> 8, 16 or 32
// (default 32: float32, NSI's default output) gives the type; little-endian unless --endian.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

SliceSourcePtr openNsi(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
