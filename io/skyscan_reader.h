// Bruker SkyScan / NRecon reconstructions: a folder of slice images PREFIX########.bmp|png|tif|jpg
// (8 or 16 bit) with the reconstruction's log PREFIX.log (PREFIX ends in "_rec"). PATH is the log
// or the folder holding it.
//
// From the log: [Reconstruction] Filename Prefix, First Section, Last Section, Section to Section
// Step, Filename Index Length and Result File Type give the slice files and their order (section
// numbers increasing: NRecon numbers them from the top of the sample down); Pixel Size (um) (else
// [Acquisition] Image Pixel Size (um)) the voxel size, (in um; stored in mm), and times the step the slice
// spacing. Without the section keys, every PREFIX<number>.<ext> file is a slice, in number order.
// Tube voltage and current, the date and the scanner go to the source metadata.
#pragma once
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

SliceSourcePtr openSkyScan(const std::string& path);

}  // namespace ctvdb::io
