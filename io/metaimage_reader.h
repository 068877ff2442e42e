// MetaImage .mhd (detached header) or .mha (header and data in one file). ElementDataFile LOCAL, a file name, LIST (slice files), or a printf pattern 'name%03d.raw first last step'. CompressedData True (zlib) is streamed.
#pragma once
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
SliceSourcePtr openMetaImage(const std::string& path);

}  // namespace ctvdb::io
