// Label images (pore ids) for 3D Slicer, ITK and VTK: a .mha (MetaImage, ElementDataFile LOCAL)
// or .nrrd with the scan's dims, spacing and origin, uint16 when the largest label fits, else
// uint32; 0 is the background. Written slice by slice from a sorted list of labelled voxels, so
// only the labelled voxels are ever held.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/progress.h"
#include "io/scan_info.h"

namespace ctvdb::io {

struct LabelVoxel {
  std::int64_t index;  // x + nx * (y + ny * z)
  std::uint32_t label;
};

// Throws InputError for an extension other than .mha or .nrrd (check it before the work with
// checkLabelImagePath), OutputError for a failed write.
void checkLabelImagePath(const std::string& path);
void writeLabelImage(const std::string& path, const ScanInfo& geometry, std::vector<LabelVoxel> labels,
                     Interrupter* progress = nullptr);

}  // namespace ctvdb::io
