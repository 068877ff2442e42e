#include "io/metaimage_writer.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>
#include <vector>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

constexpr std::int64_t kSlabBytes = 32ll << 20;

std::string fileName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool endsWithMhd(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mhd";
}

std::string joined(const std::array<double, 3>& v) {
  std::ostringstream out;
  out.precision(17);
  out << v[0] << ' ' << v[1] << ' ' << v[2];
  return out.str();
}

std::int64_t slabSlices(const ScanInfo& info) {
  return std::clamp<std::int64_t>(kSlabBytes / std::max<std::int64_t>(1, info.sliceBytes()), 1, info.dims[2]);
}

// Streams every slice of `source` into `raw`, little-endian.
void writeRaw(AtomicFile& raw, SliceSource& source, Interrupter* progress) {
  const ScanInfo& info = source.info();
  const std::int64_t nz = info.dims[2], step = slabSlices(info);
  const std::size_t elementBytes = bytesPerVoxel(info.type);
  std::vector<unsigned char> slab(static_cast<std::size_t>(step * info.sliceBytes()));
  for (std::int64_t z = 0; z < nz; z += step) {
    const std::int64_t count = std::min(step, nz - z);
    const std::size_t bytes = static_cast<std::size_t>(count * info.sliceBytes());
    source.readSlices(z, count, slab.data());
    if (hostEndian() == Endian::Big && elementBytes > 1)
      swapBytes(slab.data(), bytes / elementBytes, elementBytes);
    raw.write(slab.data(), bytes);
    if (progress && progress->wasInterrupted(percentOf(z + count, nz))) throw Cancelled();
  }
}

}  // namespace

const char* metaImageElementType(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return "MET_UCHAR";
    case VoxelType::Int16: return "MET_SHORT";
    case VoxelType::UInt16: return "MET_USHORT";
    case VoxelType::Float32: return "MET_FLOAT";
  }
  return "MET_UCHAR";
}

std::string metaImageStem(const std::string& mhdPath) {
  return endsWithMhd(mhdPath) ? mhdPath.substr(0, mhdPath.size() - 4) : mhdPath;
}

std::string metaImageHeader(const ScanInfo& info, const std::string& rawFileName) {
  std::ostringstream h;
  h << "ObjectType = Image\n"
    << "NDims = 3\n"
    << "BinaryData = True\n"
    << "BinaryDataByteOrderMSB = False\n"
    << "CompressedData = False\n"
    << "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
    << "Offset = " << joined(info.origin) << "\n"
    << "CenterOfRotation = 0 0 0\n"
    << "ElementSpacing = " << joined(info.spacing) << "\n"
    << "DimSize = " << info.dims[0] << ' ' << info.dims[1] << ' ' << info.dims[2] << "\n"
    << "ElementType = " << metaImageElementType(info.type) << "\n"
    << "ElementDataFile = " << rawFileName << "\n";
  return h.str();
}

void writeMetaImage(const std::string& mhdPath, SliceSource& source, Interrupter* progress) {
  const std::string rawPath = metaImageStem(mhdPath) + ".raw";
  if (progress) progress->start("writing MetaImage");
  {
    AtomicFile raw(rawPath);
    writeRaw(raw, source, progress);
    raw.commit();
  }
  try {
    writeFileAtomically(mhdPath, metaImageHeader(source.info(), fileName(rawPath)));
  } catch (...) {
    std::remove(rawPath.c_str());
    throw;
  }
  if (progress) progress->end();
}

}  // namespace ctvdb::io
