// A stack of 8- or 16-bit greyscale slice images (BMP, PNG, JPEG), one file a slice, decoded with
// stb_image (Debian's libstb) one slice at a time. Colour or palette images are turned to grey
// (stb's luma weights; a grey palette stays exact). Every slice must have the first's size and
// bit depth. TIFF slices go through io/tiff_reader.h instead.
#pragma once
#include <string>
#include <vector>

#include "io/slice_source.h"

namespace ctvdb::io {

// `label` names the stack in messages (a folder or a log file); `files` in slice order.
SliceSourcePtr openImageSlices(const std::string& label, const std::vector<std::string>& files, const ScanInfo& geometry);

}  // namespace ctvdb::io
