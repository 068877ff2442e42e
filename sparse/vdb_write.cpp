#include "sparse/vdb_write.h"

#include <openvdb/io/Archive.h>

#include <cerrno>
#include <fstream>

#include <xxhash.h>

#include <cstdio>
#include <cctype>
#include <cstring>
#include <vector>
#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::sparse {

namespace {

// OpenVDB's file header carries a random UUID (36 ASCII characters at byte 21, after the magic,
// the file version, the library version and the grid-offsets flag), so two writes of the same
// grids differ. ctvdb's outputs must not depend on anything but their content: the UUID is
// replaced by one made from a hash of the rest of the file (still unique per content).
constexpr long kUuidOffset = 8 + 4 + 4 + 4 + 1;
constexpr std::size_t kUuidChars = 36;

bool looksLikeUuid(const char* u) {
  for (std::size_t i = 0; i < kUuidChars; ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? u[i] != '-' : !std::isxdigit(static_cast<unsigned char>(u[i]))) return false;
  }
  return true;
}

void makeUuidDeterministic(const std::string& path, const std::string& target) {
  std::FILE* f = std::fopen(path.c_str(), "r+b");
  if (!f) throw io::OutputError(target, "cannot reopen the temporary file");
  char head[kUuidOffset + kUuidChars];
  bool ok = std::fread(head, 1, sizeof head, f) == sizeof head && looksLikeUuid(head + kUuidOffset);
  if (ok) {
    XXH3_state_t* state = XXH3_createState();
    XXH3_128bits_reset(state);
    XXH3_128bits_update(state, head, kUuidOffset);
    std::vector<char> buf(1 << 20);
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) XXH3_128bits_update(state, buf.data(), n);
    const XXH128_hash_t h = XXH3_128bits_digest(state);
    XXH3_freeState(state);
    ok = !std::ferror(f);
    char uuid[kUuidChars + 1];
    const auto hi = static_cast<unsigned long long>(h.high64), lo = static_cast<unsigned long long>(h.low64);
    std::snprintf(uuid, sizeof uuid, "%08llx-%04llx-%04llx-%04llx-%012llx", hi >> 32, (hi >> 16) & 0xFFFF, hi & 0xFFFF,
                  lo >> 48, lo & 0xFFFFFFFFFFFFull);
    ok = ok && std::fseek(f, kUuidOffset, SEEK_SET) == 0 && std::fwrite(uuid, 1, kUuidChars, f) == kUuidChars;
  }
  if (std::fclose(f) != 0) ok = false;
  if (!ok) throw io::OutputError(target, "write failed");
}

}  // namespace

// io::File::write streams into an std::ofstream it never checks, so a full disk would leave a
// truncated file that is renamed into place. Archive::write on a stream of our own, checked after
// closing, writes the same bytes and notices.
class CheckedArchive : public openvdb::io::Archive {
 public:
  void writeTo(std::ostream& os, const openvdb::GridCPtrVec& grids) const {
    Archive::write(os, grids, /*seekable=*/true, openvdb::MetaMap());
  }
};

void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids) {
  io::AtomicFile out(path);
  {
    std::ofstream os(out.tempPath(), std::ios_base::out | std::ios_base::binary | std::ios_base::trunc);
    if (!os) throw io::OutputError(path, std::string("cannot open a temporary file: ") + std::strerror(errno));
    try {
      CheckedArchive archive;
      archive.setCompression(openvdb::io::COMPRESS_BLOSC);
      archive.writeTo(os, grids);
    } catch (const std::exception& e) {
      throw io::OutputError(path, std::string("cannot write: ") + e.what());
    }
    errno = 0;
    os.close();
    if (!os) throw io::OutputError(path, std::string("write failed: ") + (errno ? std::strerror(errno) : "stream error"));
  }
  struct stat st {};
  if (::stat(out.tempPath().c_str(), &st) != 0 || st.st_size == 0) throw io::OutputError(path, "write failed");
  makeUuidDeterministic(out.tempPath(), path);
  out.commitWritten();
}

}  // namespace ctvdb::sparse
