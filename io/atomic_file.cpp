#include "io/atomic_file.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

#include "io/input_error.h"

namespace ctvdb::io {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const auto slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  std::string tmpl = dir + "." + base + ".tmp-XXXXXX";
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
    std::fclose(file_);
    file_ = nullptr;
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
