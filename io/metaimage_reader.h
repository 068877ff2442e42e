// MetaImage .mhd (detached header) or .mha (header and data in one file). ElementDataFile LOCAL, a file name, LIST (slice files), or a printf pattern 'name%03d.raw first last step'. CompressedData True (zlib) is streamed.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
// `endian` replaces the header's byte order. A TransformMatrix that flips axes is applied (the
// voxels keep their world positions); one that permutes or rotates them is refused.
SliceSourcePtr openMetaImage(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
