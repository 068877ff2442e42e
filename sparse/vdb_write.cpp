#include "sparse/vdb_write.h"

#include <openvdb/io/Archive.h>
#include <openvdb/io/GridDescriptor.h>

#include <cerrno>
#include <fstream>

#include <xxhash.h>

#include <cstdio>
#include <cctype>
#include <cstring>
#include <vector>
#include <fcntl.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <streambuf>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "sparse/freed_memory.h"

namespace ctvdb::sparse {
namespace {

// OpenVDB's file header carries a random UUID (36 ASCII characters at byte 21, after the magic,
// the file version, the library version and the grid-offsets flag), so two writes of the same
// grids differ. ctvdb's outputs must depend on nothing but their content: the UUID is replaced by
// one made from a hash of the rest of the file (still unique per content).
constexpr std::int64_t kUuidOffset = 8 + 4 + 4 + 4 + 1;
constexpr std::size_t kUuidChars = 36;

bool looksLikeUuid(const char* u) {
  for (std::size_t i = 0; i < kUuidChars; ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? u[i] != '-' : !std::isxdigit(static_cast<unsigned char>(u[i]))) return false;
  }
  return true;
}

// A seekable output stream buffer on a file descriptor that throws OutputError with the system's
// reason when a write fails (io::File::write's ofstream fails silently, so a full disk left a
// truncated file that was renamed into place). Archive::write seeks back to fill in grid offsets.
class CheckedFileBuf : public std::streambuf {
 public:
  CheckedFileBuf(const std::string& path, const std::string& target) : target_(target), buffer_(1 << 16) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd_ < 0) throw io::OutputError(target_, std::string("cannot open the temporary file: ") + std::strerror(errno));
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ~CheckedFileBuf() override {
    if (fd_ >= 0) ::close(fd_);
  }
  // Writes what is buffered, syncs and closes; throws OutputError.
  void finish() {
    drain();
    const int fd = fd_;
    fd_ = -1;
    if (::fsync(fd) != 0 && errno != EINVAL) {
      const int err = errno;
      ::close(fd);
      throw io::OutputError(target_, std::string("sync failed: ") + std::strerror(err));
    }
    if (::close(fd) != 0) throw io::OutputError(target_, std::string("close failed: ") + std::strerror(errno));
  }

 protected:
  int_type overflow(int_type c) override {
    drain();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::streamsize done = 0;
    while (done < n) {
      if (pptr() == epptr()) drain();
      const std::streamsize k = std::min<std::streamsize>(n - done, epptr() - pptr());
      std::memcpy(pptr(), s + done, static_cast<std::size_t>(k));
      pbump(static_cast<int>(k));
      done += k;
    }
    return n;
  }
  int sync() override {
    drain();
    return 0;
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    drain();
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? pos_ : end_;
    if (base + off < 0) return pos_type(off_type(-1));
    pos_ = base + off;
    return pos_type(pos_);
  }
  pos_type seekpos(pos_type p, std::ios_base::openmode which) override {
    return seekoff(off_type(p), std::ios_base::beg, which);
  }

 private:
  void drain() {
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0) {
      const ssize_t k = ::pwrite(fd_, p, n, static_cast<off_t>(pos_));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw io::OutputError(target_, std::string("write failed: ") + std::strerror(k < 0 ? errno : EIO));
      p += k;
      n -= static_cast<std::size_t>(k);
      pos_ += k;
    }
    end_ = std::max(end_, pos_);
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }

  std::string target_;
  std::vector<char> buffer_;
  int fd_ = -1;
  off_type pos_ = 0, end_ = 0;
};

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
  if (!ok) throw io::OutputError(target, std::string("write failed: ") + std::strerror(errno ? errno : EIO));
}

std::int64_t fileSize(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::int64_t>(st.st_size) : 0;
}

// Polls the size of the file being written and reports it until stopped: grid i of n, expected
// to take its memory's size in the file, spans percents [100 i / n, 100 (i + 1) / n).
class WriteWatcher {
 public:
  WriteWatcher(const std::string& path, std::size_t grids, io::Interrupter* progress)
      : path_(path), grids_(static_cast<std::int64_t>(std::max<std::size_t>(1, grids))), progress_(progress) {
    if (progress_) thread_ = std::thread([this] { run(); });
  }
  ~WriteWatcher() { stop(); }
  void beginGrid(std::size_t index, std::int64_t expected) {
    std::lock_guard<std::mutex> lock(mutex_);
    index_ = static_cast<std::int64_t>(index);
    start_ = fileSize(path_);
    expected_ = std::max<std::int64_t>(1, expected);
  }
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
      const std::int64_t within = std::min<std::int64_t>(99, (fileSize(path_) - start_) * 100 / expected_);
      const int percent = static_cast<int>(std::min<std::int64_t>(99, (index_ * 100 + std::max<std::int64_t>(0, within)) / grids_));
      if (progress_->wasInterrupted(percent)) cancelled_ = true;
    }
  }
  std::string path_;
  std::int64_t grids_;
  io::Interrupter* progress_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::int64_t index_ = 0, start_ = 0, expected_ = 1;
  bool done_ = false;
  std::atomic<bool> cancelled_{false};
};

// io::File::write is Archive::write on an ofstream it opens itself and never checks. This takes
// Archive::write's steps on a stream of ours: the stream's settings, the header, the file's
// (empty) metadata and the grid count, then Archive::writeGrid for each grid, made in its turn.
// With unique names the bytes are those of Archive::write.
class StreamArchive : public openvdb::io::Archive {
 public:
  void writeEach(std::ostream& os, const std::vector<GridMaker>& makers, WriteWatcher& watcher) const;
};

void StreamArchive::writeEach(std::ostream& os, const std::vector<GridMaker>& makers, WriteWatcher& watcher) const {
  namespace vio = openvdb::io;
  vio::StreamMetadata::Ptr meta(new vio::StreamMetadata);
  vio::setStreamMetadataPtr(os, meta, /*transfer=*/false);
  vio::setDataCompression(os, compression());
  vio::setWriteGridStatsMetadata(os, isGridStatsMetadataEnabled());
  writeHeader(os, /*seekable=*/true);
  openvdb::MetaMap().writeMeta(os);
  const auto count = static_cast<std::int32_t>(makers.size());
  os.write(reinterpret_cast<const char*>(&count), sizeof count);
  std::set<std::string> names;
  for (std::size_t i = 0; i < makers.size(); ++i) {
    {
      const openvdb::GridBase::ConstPtr grid = makers[i]();
      if (grid->getName().empty() || !names.insert(grid->getName()).second)
        throw std::logic_error("writeGridsAtomically: grid names must be unique and not empty");
      watcher.beginGrid(i, static_cast<std::int64_t>(grid->memUsage()));
      vio::GridDescriptor gd(grid->getName(), grid->type(), grid->saveFloatAsHalf());
      writeGrid(gd, grid, os, /*seekable=*/true);
      vio::setDataCompression(os, compression());  // as Archive::write: some settings are per grid
    }
    // The grid is let go of (unless its maker's caller holds it); out of core its pages go back
    // now, for the next grid may be made by other threads, in other arenas.
    returnFreedMemoryWhenBudgeted();
  }
}

}  // namespace

void writeGridsAtomically(const std::string& path, const std::vector<GridMaker>& grids, io::Interrupter* progress) {
  io::AtomicFile out(path);
  if (progress) progress->start("Writing .vdb");
  bool cancelled = false;
  {
    WriteWatcher watcher(out.tempPath(), grids.size(), progress);
    CheckedFileBuf buf(out.tempPath(), path);
    std::ostream os(&buf);
    // A failed write throws from the buffer; with badbit in the mask the stream rethrows it.
    os.exceptions(std::ios_base::badbit | std::ios_base::failbit);
    try {
      StreamArchive archive;
      archive.setCompression(openvdb::io::COMPRESS_BLOSC);
      archive.writeEach(os, grids, watcher);
      os.flush();
      buf.finish();
    } catch (const io::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      throw io::OutputError(path, std::string("cannot write: ") + e.what());
    }
    watcher.stop();
    cancelled = watcher.cancelled();
  }
  if (cancelled || (progress && progress->wasInterrupted(100))) throw io::Cancelled();  // out removes the temp file
  if (progress) progress->end();
  makeUuidDeterministic(out.tempPath(), path);
  out.commitWritten();
}

void writeGridsAtomically(const std::string& path, const openvdb::GridCPtrVec& grids, io::Interrupter* progress) {
  std::vector<GridMaker> makers;
  for (const auto& g : grids) makers.push_back([g] { return g; });
  writeGridsAtomically(path, makers, progress);
}

}  // namespace ctvdb::sparse
