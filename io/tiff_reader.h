// TIFF stacks, 8- and 16-bit greyscale (and 32-bit float): PATH is a folder of slice files (sorted by name, natural order) or one multi-page .tif/.tiff file. Read with libtiff, slice by slice.
#pragma once
#include <string>
#include <vector>

#include "io/slice_source.h"

namespace ctvdb::io {

// Throws InputError naming the file and the problem.
SliceSourcePtr openTiffStack(const std::string& path);
// The pages of `files`, in this order; `label` names the stack in messages.
SliceSourcePtr openTiffFiles(const std::string& label, const std::vector<std::string>& files);

}  // namespace ctvdb::io
