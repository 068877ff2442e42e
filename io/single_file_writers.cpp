#include "io/single_file_writers.h"

#include <sstream>

#include "io/atomic_file.h"
#include "io/metaimage_writer.h"
#include "io/slab_stream.h"

namespace ctvdb::io {
namespace {

const char* nrrdType(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Float32: return "float";
  }
  return "uint8";
}

void writeWithHeader(const std::string& path, const std::string& header, SliceSource& source, Interrupter* progress,
                     const char* what) {
  if (progress) progress->start(what);
  AtomicFile out(path);
  out.write(header);
  streamLittleEndian(source, [&](const void* data, std::size_t bytes) { out.write(data, bytes); }, progress);
  out.commit();
  if (progress) progress->end();
}

}  // namespace

std::string nrrdHeader(const ScanInfo& info) {
  std::ostringstream h;
  h.precision(17);
  h << "NRRD0004\n# written by ctvdb\ntype: " << nrrdType(info.type) << "\ndimension: 3\nspace dimension: 3\n"
    << "sizes: " << info.dims[0] << ' ' << info.dims[1] << ' ' << info.dims[2] << "\nspace directions: (" << info.spacing[0]
    << ",0,0) (0," << info.spacing[1] << ",0) (0,0," << info.spacing[2] << ")\nspace origin: (" << info.origin[0] << ','
    << info.origin[1] << ',' << info.origin[2] << ")\nspace units: \"" << info.units << "\" \"" << info.units << "\" \""
    << info.units << "\"\nkinds: domain domain domain\nendian: little\nencoding: raw\n\n";
  return h.str();
}

void writeMha(const std::string& path, SliceSource& source, Interrupter* progress) {
  writeWithHeader(path, metaImageHeader(source.info(), "LOCAL"), source, progress, "writing MetaImage");
}

void writeNrrd(const std::string& path, SliceSource& source, Interrupter* progress) {
  writeWithHeader(path, nrrdHeader(source.info()), source, progress, "writing NRRD");
}

}  // namespace ctvdb::io
