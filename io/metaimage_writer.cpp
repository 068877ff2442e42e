#include "io/metaimage_writer.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <sstream>
#include <unistd.h>
#include <vector>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/slab_stream.h"

namespace ctvdb::io {
namespace {

// An old header is read this far to find its ElementDataFile line (ours are < 1 KiB).
constexpr std::streamsize kMaxHeaderBytes = 64 << 10;

std::string fileName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool endsWithMhd(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mhd";
}

std::string joined(const std::array<double, 3>& v) {
  std::ostringstream out;
  out.precision(17);
  out << v[0] << ' ' << v[1] << ' ' << v[2];
  return out.str();
}

// Writes into an AtomicFile's temporary file and syncs it, without renaming it yet:
// AtomicFile::commit would rename at once, and both files must be on disk before either is
// renamed. AtomicFile::commitWritten renames it later (and removes it if never committed).
class TempFileWriter {
 public:
  explicit TempFileWriter(AtomicFile& target) : target_(target), file_(std::fopen(target.tempPath().c_str(), "wb")) {
    if (!file_) fail("cannot open the temporary file");
  }
  ~TempFileWriter() {
    if (file_) std::fclose(file_);
  }
  void write(const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, file_) != bytes) fail("write failed");
  }
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Flushes, syncs and closes: a full disk shows here at the latest.
  void close() {
    if (std::fflush(file_) != 0) fail("write failed");
    if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) fail("sync failed");
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (rc != 0) fail("close failed");
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    const int err = errno;
    if (file_) std::fclose(file_);
    file_ = nullptr;
    throw OutputError(target_.path(), what + ": " + std::strerror(err));
  }
  AtomicFile& target_;
  std::FILE* file_;
};

// Streams every slice of `source` into `raw`, little-endian (io/slab_stream.h).
void writeRaw(TempFileWriter& raw, SliceSource& source, Interrupter* progress) {
  streamLittleEndian(source, [&raw](const void* data, std::size_t bytes) { raw.write(data, bytes); }, progress);
}

void (*stepHook)(const char*, void*) = nullptr;
void* stepHookUser = nullptr;
std::atomic<unsigned> backupCounter{0};

void step(const char* name) {
  if (stepHook) stepHook(name, stepHookUser);
}

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

// Makes the renames in `dir` durable in the order they were made.
void syncFolder(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string lowered(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// An existing header at mhdPath whose ElementDataFile (its last line) is exactly `rawName`:
// its text, and the offset where that line starts. Anything else (no file, LOCAL data, another
// data file, not a header) needs no backup: replacing <stem>.raw cannot change what it reads.
struct OldHeader {
  std::string text;
  std::size_t dataFileLine = std::string::npos;
  bool namesRaw() const { return dataFileLine != std::string::npos; }
};

OldHeader oldHeaderNaming(const std::string& mhdPath, const std::string& rawName) {
  OldHeader h;
  std::ifstream in(mhdPath, std::ios::binary);
  if (!in) return h;
  std::string text(static_cast<std::size_t>(kMaxHeaderBytes), '\0');
  in.read(text.data(), kMaxHeaderBytes);
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.gcount() == kMaxHeaderBytes) return h;  // too long for a detached header
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    const auto eq = line.find('=');
    if (eq != std::string::npos && lowered(trimmed(line.substr(0, eq))) == "elementdatafile") {
      if (trimmed(line.substr(eq + 1)) == rawName && trimmed(text.substr(end)).empty()) {
        h.text = text;
        h.dataFileLine = at;
      }
      return h;
    }
    at = end + 1;
  }
  return h;
}

// Removes ".RAW.prev-PID-N" backups of `rawName` in `dir` made by this process or by one that
// is gone (a live process may be between its steps 2 and 4).
void removeBackups(const std::string& dir, const std::string& rawName) {
  const std::string prefix = "." + rawName + ".prev-";
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return;
  std::vector<std::string> doomed;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || !end || *end != '-') continue;
    if (pid == static_cast<long>(::getpid()) || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH))
      doomed.push_back(dir + name);
  }
  ::closedir(d);
  for (const auto& path : doomed) ::unlink(path.c_str());
}

// Step 2's backup: the old voxels under a second name.
struct Backup {
  std::string path, name;
  bool made = false;
  bool linked = false;  // a hard link (else the old voxels were renamed)
};

void backUpOldVoxels(const std::string& rawPath, Backup& b) {
  b.name = "." + fileName(rawPath) + ".prev-" + std::to_string(::getpid()) + "-" + std::to_string(backupCounter++);
  b.path = folderOf(rawPath) + b.name;
  ::unlink(b.path.c_str());  // a stale one of a dead process with our pid: nothing names it
  if (::link(rawPath.c_str(), b.path.c_str()) == 0)
    b.linked = true;
  else if (std::rename(rawPath.c_str(), b.path.c_str()) != 0)
    throw OutputError(rawPath, std::string("cannot keep the old data file while it is replaced: ") + std::strerror(errno));
  b.made = true;
  syncFolder(folderOf(rawPath));
}

// After a failure in steps 2-4, best effort and in an order that keeps the old scan readable
// all along: the old voxels back under rawPath (through a second link, so that the redirected
// header still reads them meanwhile), then the old header, then the backup goes. If a step
// fails, what is left (the redirected header and the backup) still reads as the old scan.
void restoreOldPair(const std::string& mhdPath, const std::string& rawPath, const OldHeader& old, const Backup& b,
                    bool redirected, bool rawReplaced) noexcept {
  try {
    if (!b.made) return;
    if (!redirected) {  // the old header still names rawPath; the raw was not replaced yet
      if (b.linked) ::unlink(b.path.c_str());
      else std::rename(b.path.c_str(), rawPath.c_str());
      return;
    }
    if (rawReplaced || !b.linked) {
      const std::string again = b.path + ".restore";
      ::unlink(again.c_str());
      if (::link(b.path.c_str(), again.c_str()) == 0) {
        if (std::rename(again.c_str(), rawPath.c_str()) != 0) {
          ::unlink(again.c_str());
          return;
        }
      } else if (b.linked || std::rename(b.path.c_str(), rawPath.c_str()) != 0) {
        return;  // (without hard links the old header names a missing file until it is back)
      }
      syncFolder(folderOf(rawPath));
    }
    writeFileAtomically(mhdPath, old.text);
    syncFolder(folderOf(mhdPath));
    ::unlink(b.path.c_str());
  } catch (...) {
  }
}

}  // namespace

const char* metaImageElementType(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return "MET_UCHAR";
    case VoxelType::Int16: return "MET_SHORT";
    case VoxelType::UInt16: return "MET_USHORT";
    case VoxelType::Float32: return "MET_FLOAT";
  }
  return "MET_UCHAR";
}

std::string metaImageStem(const std::string& mhdPath) {
  return endsWithMhd(mhdPath) ? mhdPath.substr(0, mhdPath.size() - 4) : mhdPath;
}

std::string metaImageHeader(const ScanInfo& info, const std::string& rawFileName) {
  std::ostringstream h;
  h << "ObjectType = Image\n"
    << "NDims = 3\n"
    << "BinaryData = True\n"
    << "BinaryDataByteOrderMSB = False\n"
    << "CompressedData = False\n"
    << "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
    << "Offset = " << joined(info.origin) << "\n"
    << "CenterOfRotation = 0 0 0\n"
    << "ElementSpacing = " << joined(info.spacing) << "\n"
    << "DimSize = " << info.dims[0] << ' ' << info.dims[1] << ' ' << info.dims[2] << "\n"
    << "ElementType = " << metaImageElementType(info.type) << "\n"
    << "ElementDataFile = " << rawFileName << "\n";
  return h.str();
}

void writeMetaImage(const std::string& mhdPath, SliceSource& source, Interrupter* progress) {
  const std::string rawPath = metaImageStem(mhdPath) + ".raw", rawName = fileName(rawPath);
  if (progress) progress->start("writing MetaImage");
  // Step 1: both files in full, on disk, under temporary names.
  AtomicFile raw(rawPath), header(mhdPath);
  {
    TempFileWriter out(raw);
    writeRaw(out, source, progress);
    out.close();
  }
  {
    TempFileWriter out(header);
    out.write(metaImageHeader(source.info(), rawName));
    out.close();
  }

  const OldHeader old = oldHeaderNaming(mhdPath, rawName);
  Backup backup;
  bool redirected = false, rawReplaced = false;
  try {
    // Step 2, only where an old header reads <stem>.raw.
    if (old.namesRaw() && ::access(rawPath.c_str(), F_OK) == 0) {
      backUpOldVoxels(rawPath, backup);
      step("backup");
      writeFileAtomically(mhdPath, old.text.substr(0, old.dataFileLine) + "ElementDataFile = " + backup.name + "\n");
      redirected = true;
      syncFolder(folderOf(mhdPath));
      step("redirect");
    }
    raw.commitWritten();  // step 3
    rawReplaced = true;
    syncFolder(folderOf(rawPath));
    step("raw");
    header.commitWritten();  // step 4: the commit point
  } catch (...) {
    if (backup.made) restoreOldPair(mhdPath, rawPath, old, backup, redirected, rawReplaced);
    else if (rawReplaced) std::remove(rawPath.c_str());
    throw;
  }
  syncFolder(folderOf(mhdPath));
  step("header");
  removeBackups(folderOf(rawPath), rawName);  // step 5
  step("cleanup");
  if (progress) progress->end();
}

void setMetaImageStepHookForTesting(void (*hook)(const char* step, void* user), void* user) {
  stepHook = hook;
  stepHookUser = user;
}

}  // namespace ctvdb::io
