#include "io/raw_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <regex>
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <memory>

#include "io/direct_read.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

std::atomic<RawRead> defaultRead{RawRead::Auto};

class RawFileSource final : public SliceSource {
 public:
  RawFileSource(std::string path, ScanInfo info, std::int64_t offset, Endian endian, RawRead mode)
      : path_(std::move(path)), info_(info), offset_(offset), swap_(endian != hostEndian()) {
    file_ = std::fopen(path_.c_str(), "rb");
    if (!file_) throw InputError(path_, std::string("cannot open: ") + std::strerror(errno));
    if (mode == RawRead::Auto) mode = defaultRead.load();
    const bool direct = mode == RawRead::Direct ||
                        (mode == RawRead::Auto && info_.totalBytes() >= kDirectFrom &&
                         residentFraction(::fileno(file_), offset_, info_.totalBytes()) < 0.5);
    if (direct) direct_ = std::make_unique<DirectReader>(path_);
    if (direct_ && !direct_->ok()) direct_.reset();
  }
  ~RawFileSource() override {
    if (file_) std::fclose(file_);
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }
  bool seekable() const override { return true; }  // fseeko to the slice

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    const std::int64_t sliceBytes = info_.sliceBytes();
    const std::int64_t pos = offset_ + z0 * sliceBytes;
    const std::size_t want = static_cast<std::size_t>(count * sliceBytes);
    if (direct_) {
      const std::int64_t got = direct_->read(pos, static_cast<std::int64_t>(want), dst);
      if (got < 0) throw InputError(path_, std::string("read error: ") + std::strerror(errno));
      if (got != static_cast<std::int64_t>(want)) throw truncated(z0, got);
    } else {
      readCached(pos, want, z0, dst);
    }
    if (swap_) swapBytes(dst, want / bytesPerVoxel(info_.type), bytesPerVoxel(info_.type));
  }

 private:
  static constexpr std::int64_t kDirectFrom = std::int64_t(256) << 20;

  InputError truncated(std::int64_t z0, std::int64_t got) const {
    return InputError(path_, "truncated data: slice " + std::to_string(z0 + got / info_.sliceBytes()) + " of " +
                                 std::to_string(info_.dims[2]) + " is missing");
  }

  void readCached(std::int64_t pos, std::size_t want, std::int64_t z0, void* dst) {
    if (pos != position_) {
      if (fseeko(file_, static_cast<off_t>(pos), SEEK_SET) != 0)
        throw InputError(path_, std::string("cannot seek: ") + std::strerror(errno));
      position_ = pos;
    }
    const std::size_t got = std::fread(dst, 1, want, file_);
    position_ += static_cast<std::int64_t>(got);
    if (got != want) {
      if (std::ferror(file_)) throw InputError(path_, std::string("read error: ") + std::strerror(errno));
      throw truncated(z0, static_cast<std::int64_t>(got));
    }
    prefetch(position_, static_cast<std::int64_t>(want));
  }

  // Readers take slabs in z order: the kernel is asked to read the next one now, in the
  // background, while this one is built (its own readahead is 128 KB at a time, latency-bound on
  // a virtual disk). Only a hint: nothing happens for pages already cached or past the end.
  void prefetch(std::int64_t pos, std::int64_t bytes) const {
    const std::int64_t end = offset_ + info_.totalBytes();
    if (pos >= end) return;
    ::posix_fadvise(::fileno(file_), static_cast<off_t>(pos), static_cast<off_t>(std::min(bytes, end - pos)),
                    POSIX_FADV_WILLNEED);
  }

  std::string path_;
  ScanInfo info_;
  std::int64_t offset_;
  bool swap_;
  std::FILE* file_ = nullptr;
  std::int64_t position_ = -1;
  std::unique_ptr<DirectReader> direct_;  // set: the file is read past the page cache
};

}  // namespace

void setDefaultRawRead(RawRead mode) { defaultRead.store(mode); }

bool parseRawFileName(const std::string& path, std::array<std::int64_t, 3>* dims, VoxelType* type) {
  const std::string name = path.substr(path.find_last_of('/') + 1);
  static const std::regex re(R"((\d+)x(\d+)x(\d+)[_.-]([A-Za-z]+[0-9]*))");
  std::smatch m;
  if (!std::regex_search(name, m, re)) return false;
  auto t = parseVoxelType(m[4].str());
  if (!t) return false;
  try {
    *dims = {std::stoll(m[1].str()), std::stoll(m[2].str()), std::stoll(m[3].str())};
  } catch (const std::exception&) {
    return false;
  }
  *type = *t;
  return true;
}

SliceSourcePtr openRawData(const std::string& dataFile, const ScanInfo& info, std::int64_t headerBytes,
                           Endian endian, bool exactSize, const std::string& describedBy, RawRead mode) {
  const std::string header = describedBy.empty() ? dataFile : describedBy;
  validateScanInfo(header, info);
  if (headerBytes < 0) throw InputError(header, "negative header size " + std::to_string(headerBytes));
  struct stat st {};
  if (::stat(dataFile.c_str(), &st) != 0)
    throw InputError(dataFile, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(dataFile, "not a regular file");
  std::int64_t need = 0;
  if (__builtin_add_overflow(headerBytes, info.totalBytes(), &need))
    throw InputError(header, "impossible header size " + std::to_string(headerBytes) + ": the byte count overflows");
  const std::int64_t have = static_cast<std::int64_t>(st.st_size);
  const std::string what = dimsString(info.dims) + " " + toString(info.type) +
                           (headerBytes ? " after a " + std::to_string(headerBytes) + "-byte header" : "");
  if (have < need) {
    const std::string sizes = what + " needs " + std::to_string(need) + " bytes, the file has " + std::to_string(have);
    // Named by the header that described it: "big.mhd: data file w.raw is truncated: ...".
    if (header != dataFile)
      throw InputError(header, "data file " + dataFile.substr(dataFile.find_last_of('/') + 1) + " is truncated: " + sizes);
    throw InputError(dataFile, "truncated data: " + sizes);
  }
  if (exactSize && have > need)
    throw InputError(dataFile, "header and data sizes disagree: " + what + " needs " + std::to_string(need) +
                                   " bytes, the file has " + std::to_string(have));
  return std::make_unique<RawFileSource>(dataFile, info, headerBytes, endian, mode);
}

SliceSourcePtr openRaw(const std::string& path, const RawOptions& options) {
  ScanInfo info;
  std::array<std::int64_t, 3> nameDims{};
  VoxelType nameType{};
  const bool fromName = parseRawFileName(path, &nameDims, &nameType);
  if (options.dims) info.dims = *options.dims;
  else if (fromName) info.dims = nameDims;
  else throw InputError(path, "raw file without dimensions: pass --dims X Y Z or name it like scan_256x256x128_uint8.raw");
  if (options.type) info.type = *options.type;
  else if (fromName) info.type = nameType;
  else throw InputError(path, "raw file without a voxel type: pass --type uint8|int16|uint16|float32");
  info.spacing = options.spacing;
  return openRawData(path, info, options.headerBytes, options.endian, /*exactSize=*/true);
}

}  // namespace ctvdb::io
