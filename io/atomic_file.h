// Every file ctvdb writes goes through AtomicFile: the bytes go to a temporary file in the same
// folder, which replaces the target only on commit(). A failed write (full disk, a crash, an
// exception) leaves the previous file intact and no half-written output. The temporary file is
// ".NAME.tmp-PID-XXXXXX"; one left by a killed process is removed by the next write of NAME.
#pragma once
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace ctvdb::io {

class AtomicFile {
 public:
  // Throws OutputError if the temporary file cannot be created.
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t bytes);  // throws OutputError
  void write(std::string_view text) { write(text.data(), text.size()); }
  // Flushes, syncs, closes and renames over the target. Throws OutputError on any failure.
  void commit();

  const std::string& path() const { return path_; }
  // The temporary file's path, for writers (OpenVDB, libpng) that need a file name of their own:
  // write there, close it, then call commitWritten().
  const std::string& tempPath() const { return temp_; }
  void commitWritten();

 private:
  void fail(const std::string& what);
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Writes a whole text or binary blob atomically.
void writeFileAtomically(const std::string& path, std::string_view contents);

}  // namespace ctvdb::io
