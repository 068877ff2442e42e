// Writes OpenVDB grids to a .vdb file atomically (a temporary file in the same folder, renamed on
// success), Blosc-compressed. Throws io::OutputError naming the file.
#pragma once
#include <openvdb/openvdb.h>

#include <string>

namespace ctvdb::sparse {

void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids);

}  // namespace ctvdb::sparse
