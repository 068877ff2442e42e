// VGSTUDIO MAX project files (.vgl): gzip-compressed XML. Each volume the project imported from
// raw data is an <object class="VGLSampleGridImportRaw"> whose <property name="..."> children
// give FileName, GridSize (X Y Z), SamplingDistance (the voxel size), SampleDataType (UInt8,
// Int16, UInt16, Float) and Origin; the voxels are that raw file, little-endian, no header (as
// open_iA reads them). The first such volume is read; `info` lists the others. A FileName with
// a Windows path that does not exist here is looked up by its base name beside the .vgl.
#pragma once
#include <optional>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

SliceSourcePtr openVgl(const std::string& path, std::optional<Endian> endian = {});

}  // namespace ctvdb::io
