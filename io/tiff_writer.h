// Scans written as TIFF for tools that want slices (Fiji/ImageJ, tifffile, Avizo): one
// multi-page file (PATH ends in .tif or .tiff; BigTIFF when the voxels exceed 2 GB) or a folder
// of single-page slices NAME_00000.tif (PATH ends in '/', or names a folder). Samples as the scan
// has them: 8- or 16-bit unsigned, 16-bit signed, 32-bit float; uncompressed strips. The
// resolution tags carry the spacing (XResolution = 1 / spacing x, YResolution = 1 / spacing y,
// in pixels per unit) and an ImageJ description the unit and the slice spacing, as ImageJ
// writes them, so ImageJ, tifffile and ctvdb read the spacing back.
// A multi-page file goes through io::AtomicFile; a folder is filled under a temporary name and
// renamed into place (it must not exist yet, or be empty).
#pragma once
#include <string>

#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

// True for paths written as a folder of slices.
bool isTiffFolderPath(const std::string& path);
// Throws OutputError.
void writeTiff(const std::string& path, SliceSource& source, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
