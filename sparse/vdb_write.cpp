#include "sparse/vdb_write.h"

#include <openvdb/io/File.h>

#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::sparse {

void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids) {
  io::AtomicFile out(path);
  try {
    openvdb::io::File file(out.tempPath());
    file.setCompression(openvdb::io::COMPRESS_BLOSC);
    file.write(grids);
    file.close();
  } catch (const std::exception& e) {
    throw io::OutputError(path, std::string("cannot write: ") + e.what());
  }
  struct stat st {};
  if (::stat(out.tempPath().c_str(), &st) != 0 || st.st_size == 0) throw io::OutputError(path, "write failed");
  out.commitWritten();
}

}  // namespace ctvdb::sparse
