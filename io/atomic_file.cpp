#include "io/atomic_file.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/input_error.h"

namespace ctvdb::io {

namespace {

// Temporary files are named ".BASE.tmp-PID-XXXXXX". A process killed while writing (SIGKILL, a
// crash, a power cut) leaves its temporary file behind; the next write of the same target removes
// those whose process is gone. Targets themselves are never touched.
void removeStaleTemporaries(const std::string& dir, const std::string& base) {
  const std::string prefix = "." + base + ".tmp-";
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || !end || *end != '-' || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) ::unlink((dir + name).c_str());
  }
  ::closedir(d);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const auto slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  removeStaleTemporaries(dir, base);
  std::string tmpl = dir + "." + base + ".tmp-" + std::to_string(::getpid()) + "-XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw OutputError(path_, std::string("cannot create a temporary file: ") + std::strerror(errno));
  ::fchmod(fd, 0644);
  temp_ = tmpl;
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    ::close(fd);
    ::unlink(temp_.c_str());
    throw OutputError(path_, std::string("cannot open a temporary file: ") + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::fail(const std::string& what) {
  const int err = errno;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  ::unlink(temp_.c_str());
  throw OutputError(path_, what + ": " + std::strerror(err));
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (!file_) throw OutputError(path_, "write after close");
  if (bytes && std::fwrite(data, 1, bytes, file_) != bytes) fail("write failed");
}

void AtomicFile::commit() {
  if (!file_) throw OutputError(path_, "commit after close");
  if (std::fflush(file_) != 0) fail("write failed");
  if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) fail("sync failed");
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) fail("close failed");
  commitWritten();
}

void AtomicFile::commitWritten() {
  if (file_) {
    // Opened by us but written through tempPath() by another writer: flush that writer's bytes
    // to disk too, so a crash after the rename cannot leave an empty file in place.
    std::fclose(file_);
    file_ = nullptr;
    const int fd = ::open(temp_.c_str(), O_RDONLY);
    if (fd < 0) fail("cannot reopen the temporary file");
    if (::fsync(fd) != 0 && errno != EINVAL) {
      const int err = errno;
      ::close(fd);
      errno = err;
      fail("sync failed");
    }
    ::close(fd);
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file into place");
  committed_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

}  // namespace ctvdb::io
