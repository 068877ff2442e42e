// Nikon Metrology (X-Tek, CT Pro / Inspect-X) reconstructions: an .xtekct or .xtekVolume INI
// header ([XTekCT]) and the volume in a .vol (or .raw) file beside it: raw little-endian samples,
// X fastest. VoxelsX/Y/Z give the size, VoxelSizeX/Y/Z the voxel size (in Units, mm when none),
// OffsetX/Y/Z are kept as metadata (the origin is 0). The type comes from DataType / VolumeDataType / BitsPerVoxel
// when the header has one; CT Pro writes float32, and 8- and 16-bit exports are told from the
// data file's size otherwise. The data file is the one `VolumeName` (or `Name`) names, else
// <stem>.vol, else <stem>.raw.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

SliceSourcePtr openNikon(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
