// VGStudio MAX .vgi header with its .vol/.raw data file.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
// `endian` replaces the header's byte order (little when it has none).
SliceSourcePtr openVgi(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
