// Writes a SliceSource as a MetaImage: PATH.mhd (a text header) and <stem>.raw beside it
// (little-endian, uncompressed). Slabs of slices are streamed; the volume is never held whole.
// The pair is replaced as one: see writeMetaImage.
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

// Writes PATH.mhd and <stem>.raw so that, at every instant, even after a crash or a power cut
// between two renames, PATH.mhd names a data file that holds its own voxels: the old scan or
// the new one, never a new .raw under an old header. (The reader's exact-size check would
// catch a mixed pair only when the sizes differ; a rerun with another spacing, origin, seed or
// type of the same width has the same size.) The .mhd is the commit point. The steps:
//   1. The new voxels and the new header go to temporary files, flushed and synced: a full
//      disk or a cancel fails here, before anything is renamed, and removes both.
//   2. If PATH.mhd exists and names <stem>.raw, the old voxels get a second name, a hard link
//      ".<stem>.raw.prev-PID-N", and PATH.mhd is replaced (atomically) by the old header
//      naming that link: still the old scan, read through the link.
//   3. The new voxels are renamed over <stem>.raw (the old scan still reads through the link).
//   4. The new header is renamed over PATH.mhd: the commit.
//   5. The link is removed, with any ".<stem>.raw.prev-*" left by a process that died between
//      steps 2 and 4 (nothing names them once step 4 is done).
// The folder is synced after each rename, so a power cut cannot reorder them. A failure in
// steps 2-4 puts the old pair back as it was (byte for byte); if even that fails, the old scan
// stays readable through the link. Where hard links are not supported (FAT, some network file
// systems) step 2 renames the old voxels instead, so until the header is replaced the old
// header names a missing file (an error on read, never a mixed scan).
// Calls progress->wasInterrupted(percent) after each slab and throws Cancelled when it
// returns true (nothing is left behind). Throws OutputError.
void writeMetaImage(const std::string& mhdPath, SliceSource& source, Interrupter* progress = nullptr);

// Test hook: called after each step of writeMetaImage that changes the folder, with the step's
// name ("backup", "redirect", "raw", "header", "cleanup"). A hook that throws simulates a failure
// there; one that copies the folder simulates a crash. Pass nullptr to remove it. Not thread-safe.
void setMetaImageStepHookForTesting(void (*hook)(const char* step, void* user), void* user = nullptr);

}  // namespace ctvdb::io
