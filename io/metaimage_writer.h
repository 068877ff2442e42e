// Writes a SliceSource as a MetaImage: PATH.mhd (a text header) and <stem>.raw beside it
// (little-endian, uncompressed). Slabs of slices are streamed; the volume is never held whole.
#pragma once
#include <string>

#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

// "MET_UCHAR", "MET_SHORT", "MET_USHORT", "MET_FLOAT".
const char* metaImageElementType(VoxelType type);

// The path without a trailing ".mhd" (any case): "a/b/scan.mhd" -> "a/b/scan".
std::string metaImageStem(const std::string& mhdPath);

// The header text that describes `info` with its data in `rawFileName` (a name, not a path).
std::string metaImageHeader(const ScanInfo& info, const std::string& rawFileName);

// Writes <stem>.raw, then PATH.mhd, each through AtomicFile: the raw is committed first; if the
// header then fails the raw is removed. Calls progress->wasInterrupted(percent) after each slab
// and throws Cancelled when it returns true (nothing is left behind). Throws OutputError.
void writeMetaImage(const std::string& mhdPath, SliceSource& source, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
