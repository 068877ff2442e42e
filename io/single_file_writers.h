// Scans written as one file each, header and voxels together, streamed slab by slab through
// io::AtomicFile (no half-written file on a full disk or a cancel):
//   .mha   MetaImage with ElementDataFile = LOCAL (io/metaimage_writer.h writes .mhd + .raw)
//   .nrrd  NRRD0004, raw encoding, little-endian, `space directions` and `space origin` from the
//          spacing and origin, `space units` from the units
// Both are read by ITK, 3D Slicer, VTK and teem's unu.
#pragma once
#include <string>

#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

// The NRRD header (ending in the blank line before the voxels).
std::string nrrdHeader(const ScanInfo& info);

void writeMha(const std::string& path, SliceSource& source, Interrupter* progress = nullptr);
void writeNrrd(const std::string& path, SliceSource& source, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
