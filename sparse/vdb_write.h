// Writes OpenVDB grids to a .vdb file atomically (a temporary file in the same folder, renamed on
// success), Blosc-compressed. Throws io::OutputError naming the file.
#pragma once
#include <openvdb/openvdb.h>

#include <functional>
#include <string>
#include <vector>

#include "io/progress.h"

namespace ctvdb::sparse {

// progress: the bytes written so far against the grids' memory (an estimate, so it stops at
// 99 % until the end). OpenVDB's writer cannot be stopped midway: a cancel is noticed while it
// writes and takes effect when it returns, leaving no file (io::Cancelled).
void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids,
                          io::Interrupter* progress = nullptr);

// A grid made when its turn to be written comes, and let go of once written, so that a file's
// grids are never in memory together. The file is the one the grids would make written at once;
// their names must be unique and not empty.
using GridMaker = std::function<openvdb::GridBase::ConstPtr()>;
void writeGridsAtomically(const std::string& path, const std::vector<GridMaker>& grids,
                          io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
