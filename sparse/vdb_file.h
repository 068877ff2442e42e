// .vdb files. ctvdb's own files keep the scan's storage type (UInt8Grid, UInt16Grid, FloatGrid)
// and its metadata; `asFloat` writes a standard FloatGrid named "density" with the values as
// read, which any OpenVDB reader (pyopenvdb, Houdini, Blender) opens.
#pragma once
#include <string>

#include "io/progress.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

// Atomic: the file is written to a temporary file and renamed. Throws io::OutputError.
void writeVolumeVdb(const Volume& volume, const std::string& path, bool asFloat, io::Interrupter* progress = nullptr);

// Reads ctvdb's own files and standard FloatGrids (the grid named "density", else the first
// FloatGrid). Throws io::InputError naming the file and the problem.
Volume readVolumeVdb(const std::string& path);

}  // namespace ctvdb::sparse
