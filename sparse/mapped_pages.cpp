#include "sparse/mapped_pages.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ctvdb::sparse {

std::int64_t releaseMappedPages(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  std::ifstream maps("/proc/self/maps");
  std::int64_t released = 0;
  std::string line;
  while (std::getline(maps, line)) {
    // start-end perms offset major:minor inode path
    unsigned long long start = 0, end = 0, offset = 0, inode = 0;
    unsigned int maj = 0, mnr = 0;
    char perms[8] = {};
    if (std::sscanf(line.c_str(), "%llx-%llx %7s %llx %x:%x %llu", &start, &end, perms, &offset, &maj, &mnr,
                    &inode) != 7)
      continue;
    if (inode != static_cast<unsigned long long>(st.st_ino) || maj != major(st.st_dev) || mnr != minor(st.st_dev))
      continue;
    if (perms[1] == 'w') continue;  // only read-only mappings: nothing written could be lost
    if (::madvise(reinterpret_cast<void*>(start), static_cast<std::size_t>(end - start), MADV_DONTNEED) == 0)
      released += static_cast<std::int64_t>(end - start);
  }
  return released;
}

MappedPageReleaser::MappedPageReleaser(std::string path, int intervalMs)
    : path_(std::move(path)), intervalMs_(intervalMs) {
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::milliseconds(intervalMs_));
      if (!stop_) releaseMappedPages(path_);
    }
  });
}

MappedPageReleaser::~MappedPageReleaser() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  releaseMappedPages(path_);
}

namespace {

// A "Name:   N kB" line of /proc/self/status, in bytes; 0 where it is missing.
std::int64_t statusBytes(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(field + ":", 0) == 0) {
      std::istringstream in(line.substr(field.size() + 1));
      std::int64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
  return 0;
}

}  // namespace

std::int64_t residentBytes() { return statusBytes("VmRSS"); }
std::int64_t residentFileBytes() { return statusBytes("RssFile"); }

}  // namespace ctvdb::sparse
