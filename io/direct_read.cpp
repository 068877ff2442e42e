#include "io/direct_read.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace ctvdb::io {
namespace {

constexpr std::int64_t kAlign = 4096;                // a multiple of every block size O_DIRECT asks for
constexpr std::int64_t kBounceBytes = 8 << 20;        // the aligned buffer for unaligned reads

std::int64_t alignDown(std::int64_t x) { return x & ~(kAlign - 1); }
bool aligned(std::int64_t x) { return (x & (kAlign - 1)) == 0; }

}  // namespace

double residentFraction(int fd, std::int64_t offset, std::int64_t bytes) {
  if (bytes <= 0) return 1.0;
  const long page = ::sysconf(_SC_PAGESIZE);
  const std::int64_t begin = offset / page * page, length = offset + bytes - begin;
  void* map = ::mmap(nullptr, static_cast<std::size_t>(length), PROT_READ, MAP_SHARED, fd, static_cast<off_t>(begin));
  if (map == MAP_FAILED) return 1.0;
  std::vector<unsigned char> pages(static_cast<std::size_t>((length + page - 1) / page));
  const bool known = ::mincore(map, static_cast<std::size_t>(length), pages.data()) == 0;
  ::munmap(map, static_cast<std::size_t>(length));
  if (!known) return 1.0;
  std::int64_t resident = 0;
  for (unsigned char p : pages) resident += p & 1;
  return static_cast<double>(resident) / static_cast<double>(pages.size());
}

void DirectReader::FreeAligned::operator()(char* p) const { std::free(p); }

DirectReader::DirectReader(const std::string& path) {
#ifdef O_DIRECT
  fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECT | O_CLOEXEC);
#else
  (void)path;
#endif
}

DirectReader::~DirectReader() {
  if (fd_ >= 0) ::close(fd_);
}

// pread until n bytes, the end of the file or an error; pos, n and dst aligned.
std::int64_t DirectReader::readAligned(std::int64_t pos, std::int64_t n, char* dst) {
  std::int64_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd_, dst + done, static_cast<std::size_t>(n - done), static_cast<off_t>(pos + done));
    if (got < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (got == 0) break;
    done += got;
    if (!aligned(got)) break;  // a short read ends only at the end of the file
  }
  return done;
}

std::int64_t DirectReader::read(std::int64_t pos, std::int64_t n, void* dst) {
  char* out = static_cast<char*>(dst);
  if (aligned(pos) && aligned(n) && aligned(static_cast<std::int64_t>(reinterpret_cast<std::uintptr_t>(out))))
    return readAligned(pos, n, out);
  if (!bounce_) {
    void* p = nullptr;
    if (::posix_memalign(&p, kAlign, kBounceBytes) != 0) {
      errno = ENOMEM;
      return -1;
    }
    bounce_.reset(static_cast<char*>(p));
  }
  std::int64_t done = 0;
  while (done < n) {
    const std::int64_t at = pos + done, from = alignDown(at);
    const std::int64_t want = std::min(kBounceBytes, alignDown(at + (n - done) + kAlign - 1) - from);
    const std::int64_t got = readAligned(from, want, bounce_.get());
    if (got < 0) return -1;
    const std::int64_t useful = std::min(got - (at - from), n - done);
    if (useful <= 0) break;
    std::memcpy(out + done, bounce_.get() + (at - from), static_cast<std::size_t>(useful));
    done += useful;
    if (got < want) break;  // the end of the file
  }
  return done;
}

}  // namespace ctvdb::io
