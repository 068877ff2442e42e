#include "sparse/vdb_write.h"

#include <openvdb/io/File.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::sparse {
namespace {

std::int64_t fileSize(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::int64_t>(st.st_size) : 0;
}

// Polls the size of the file being written and reports it until stopped.
class WriteWatcher {
 public:
  WriteWatcher(const std::string& path, std::int64_t expected, io::Interrupter* progress)
      : path_(path), expected_(std::max<std::int64_t>(1, expected)), progress_(progress) {
    if (progress_) thread_ = std::thread([this] { run(); });
  }
  ~WriteWatcher() { stop(); }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  bool cancelled() const { return cancelled_; }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return done_; })) {
      const int percent = static_cast<int>(std::min<std::int64_t>(99, fileSize(path_) * 100 / expected_));
      if (progress_->wasInterrupted(percent)) cancelled_ = true;
    }
  }
  std::string path_;
  std::int64_t expected_;
  io::Interrupter* progress_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::atomic<bool> cancelled_{false};
};

}  // namespace

void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids, io::Interrupter* progress) {
  io::AtomicFile out(path);
  std::int64_t expected = 0;
  for (const auto& g : grids) expected += static_cast<std::int64_t>(g->memUsage());
  if (progress) progress->start("Writing .vdb");
  bool cancelled = false;
  try {
    WriteWatcher watcher(out.tempPath(), expected, progress);
    openvdb::io::File file(out.tempPath());
    file.setCompression(openvdb::io::COMPRESS_BLOSC);
    file.write(grids);
    file.close();
    watcher.stop();
    cancelled = watcher.cancelled();
  } catch (const std::exception& e) {
    throw io::OutputError(path, std::string("cannot write: ") + e.what());
  }
  if (cancelled || (progress && progress->wasInterrupted(100))) throw io::Cancelled();  // out removes the temp file
  if (progress) progress->end();
  struct stat st {};
  if (::stat(out.tempPath().c_str(), &st) != 0 || st.st_size == 0) throw io::OutputError(path, "write failed");
  out.commitWritten();
}

}  // namespace ctvdb::sparse
