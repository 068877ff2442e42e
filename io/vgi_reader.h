// VGStudio MAX .vgi header with its .vol/.raw data file.
#pragma once
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
SliceSourcePtr openVgi(const std::string& path);

}  // namespace ctvdb::io
