// A SliceSource with another description of the same voxels: the spacing, origin, units or
// source metadata replaced (--spacing and --origin; a SkyScan log's pixel size over its slice
// images). The dims and type must stay those of the voxels.
#pragma once
#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError if `info` changes the dims or type, or fails validateScanInfo.
SliceSourcePtr overrideInfo(SliceSourcePtr source, const ScanInfo& info);

}  // namespace ctvdb::io
