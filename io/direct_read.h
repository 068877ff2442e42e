// Reading a large file that is not in the page cache past the cache (O_DIRECT): the disk's DMA
// goes straight into the reader's buffers, with no page-cache pages to allocate and no copy out
// of them. On the development VM a cold 8 GB raw file reads at 2.6-3.0 GB/s this way against
// 0.8-1.2 GB/s through the cache (`dd`, bench/RESULTS.md), and the job's memory does not sit
// beside 8 GB of cached file. A file that is mostly cached is read through the cache, which is
// faster still (10 GB/s). Linux only; where O_DIRECT is refused (tmpfs, some network file
// systems) the caller reads through the cache.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

namespace ctvdb::io {

// The fraction (0..1) of the pages of bytes [offset, offset + bytes) of the open file `fd` that
// are in the page cache (mincore over a read-only mapping); 1 when it cannot tell.
double residentFraction(int fd, std::int64_t offset, std::int64_t bytes);

class DirectReader {
 public:
  // Opens `path` for direct reads; ok() is false where the system refuses them.
  explicit DirectReader(const std::string& path);
  ~DirectReader();
  DirectReader(const DirectReader&) = delete;
  DirectReader& operator=(const DirectReader&) = delete;
  bool ok() const { return fd_ >= 0; }

  // Reads bytes [pos, pos + n) into dst: straight into it where pos, n and dst are aligned to
  // the device's blocks, else through an aligned buffer of at most 8 MB at a time. Returns the
  // bytes read (fewer at the end of the file); sets errno and returns -1 on an error.
  std::int64_t read(std::int64_t pos, std::int64_t n, void* dst);

 private:
  std::int64_t readAligned(std::int64_t pos, std::int64_t n, char* dst);
  int fd_ = -1;
  struct FreeAligned {
    void operator()(char* p) const;
  };
  std::unique_ptr<char, FreeAligned> bounce_;
};

}  // namespace ctvdb::io
