// NRRD .nrrd (attached) or .nhdr (detached data file). Encodings raw and gzip (streamed). Spacings, space directions (axis-aligned), space origin.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
// `endian` replaces the header's byte order.
SliceSourcePtr openNrrd(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
