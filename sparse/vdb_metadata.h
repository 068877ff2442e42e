// The VolumeInfo recorded in the metadata of a ctvdb .vdb grid. For sparse/ sources only.
#pragma once
#include <openvdb/openvdb.h>

#include <string>

#include "sparse/volume.h"

namespace ctvdb::sparse {

// Fills *info from the grid's transform and metadata. Returns false for a grid without ctvdb's
// dims (a foreign FloatGrid: only storage, spacing, origin and units are filled). Throws
// io::InputError for an unsupported grid type or impossible dims.
bool readVolumeInfo(const openvdb::GridBase& grid, const std::string& path, VolumeInfo* info);

}  // namespace ctvdb::sparse
