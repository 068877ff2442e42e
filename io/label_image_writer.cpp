#include "io/label_image_writer.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "io/header_text.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

bool isNrrd(const std::string& path) {
  return header::toLower(std::filesystem::path(path).extension().string()) == ".nrrd";
}

std::string labelHeader(const std::string& path, const ScanInfo& g, bool wide) {
  std::ostringstream h;
  h.precision(17);
  if (isNrrd(path)) {
    h << "NRRD0004\n# pore labels written by ctvdb\ntype: " << (wide ? "uint32" : "uint16")
      << "\ndimension: 3\nspace dimension: 3\nsizes: " << g.dims[0] << ' ' << g.dims[1] << ' ' << g.dims[2]
      << "\nspace directions: (" << g.spacing[0] << ",0,0) (0," << g.spacing[1] << ",0) (0,0," << g.spacing[2]
      << ")\nspace origin: (" << g.origin[0] << ',' << g.origin[1] << ',' << g.origin[2]
      << ")\nkinds: domain domain domain\nendian: little\nencoding: raw\n\n";
  } else {
    h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = False\n"
      << "TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = " << g.origin[0] << ' ' << g.origin[1] << ' ' << g.origin[2]
      << "\nElementSpacing = " << g.spacing[0] << ' ' << g.spacing[1] << ' ' << g.spacing[2] << "\nDimSize = " << g.dims[0]
      << ' ' << g.dims[1] << ' ' << g.dims[2] << "\nElementType = " << (wide ? "MET_UINT" : "MET_USHORT")
      << "\nElementDataFile = LOCAL\n";
  }
  return h.str();
}

template <typename T>
void writeSlices(AtomicFile& out, const ScanInfo& g, const std::vector<LabelVoxel>& labels, Interrupter* progress) {
  std::vector<T> slice(static_cast<std::size_t>(g.sliceVoxels()));
  auto next = labels.begin();
  for (std::int64_t z = 0; z < g.dims[2]; ++z) {
    std::fill(slice.begin(), slice.end(), T(0));
    const std::int64_t base = z * g.sliceVoxels(), end = base + g.sliceVoxels();
    for (; next != labels.end() && next->index < end; ++next) slice[static_cast<std::size_t>(next->index - base)] = static_cast<T>(next->label);
    if (hostEndian() == Endian::Big) swapBytes(slice.data(), slice.size(), sizeof(T));
    out.write(slice.data(), slice.size() * sizeof(T));
    if (progress && progress->wasInterrupted(percentOf(z + 1, g.dims[2]))) throw Cancelled();
  }
}

}  // namespace

void checkLabelImagePath(const std::string& path) {
  const std::string ext = header::toLower(std::filesystem::path(path).extension().string());
  if (ext != ".mha" && ext != ".nrrd")
    throw InputError(path, "label images are written as .mha or .nrrd, not " + (ext.empty() ? std::string("a file without an extension") : ext));
}

void writeLabelImage(const std::string& path, const ScanInfo& geometry, std::vector<LabelVoxel> labels, Interrupter* progress) {
  checkLabelImagePath(path);
  validateScanInfo(path, geometry);
  std::sort(labels.begin(), labels.end(), [](const LabelVoxel& a, const LabelVoxel& b) { return a.index < b.index; });
  std::uint32_t maxLabel = 0;
  for (const auto& l : labels) {
    if (l.index < 0 || l.index >= geometry.voxelCount()) throw OutputError(path, "internal: a label outside the scan");
    maxLabel = std::max(maxLabel, l.label);
  }
  const bool wide = maxLabel > 65535;
  if (progress) progress->start("writing labels");
  AtomicFile out(path);
  out.write(labelHeader(path, geometry, wide));
  if (wide) writeSlices<std::uint32_t>(out, geometry, labels, progress);
  else writeSlices<std::uint16_t>(out, geometry, labels, progress);
  out.commit();
  if (progress) progress->end();
}

}  // namespace ctvdb::io
