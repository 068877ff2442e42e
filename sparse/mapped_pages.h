// Pages of a memory-mapped file that a process has touched count in its resident set (VmRSS, the
// peak that getrusage and /usr/bin/time -v report), though the kernel may drop them at will. OpenVDB's
// delayed loading maps a whole .vdb and reads it through the mapping: reading a grid's topology
// passes every page of the file (it seeks over each leaf's buffer, but reads the leaf's header),
// and loading a leaf touches its pages. releaseMappedPages gives those pages back: madvise
// (MADV_DONTNEED) on every mapping of the file found in /proc/self/maps. The pages stay in the page
// cache (the file is read-only: nothing is lost), and a later touch maps them again.
// No OpenVDB here.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace ctvdb::sparse {

// Releases this process's mapped pages of the file at `path` (every mapping of its inode); returns
// the bytes of the mappings advised (0 when the file is not mapped, or on a system without
// /proc/self/maps).
std::int64_t releaseMappedPages(const std::string& path);

// While it lives, a thread releases the file's mapped pages every `intervalMs` milliseconds: for a
// long read through the mapping that cannot be paused (OpenVDB reading a delay-loaded grid).
class MappedPageReleaser {
 public:
  MappedPageReleaser(std::string path, int intervalMs);
  ~MappedPageReleaser();
  MappedPageReleaser(const MappedPageReleaser&) = delete;
  MappedPageReleaser& operator=(const MappedPageReleaser&) = delete;

 private:
  std::string path_;
  int intervalMs_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

// This process's resident set (VmRSS in /proc/self/status) in bytes, 0 where it cannot be told.
std::int64_t residentBytes();
// The file-backed part of it (RssFile): mapped files' pages, without the heap (whose size a
// sanitizer's allocator changes at will).
std::int64_t residentFileBytes();

}  // namespace ctvdb::sparse
