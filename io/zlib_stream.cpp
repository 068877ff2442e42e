#include "io/zlib_stream.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "io/header_text.h"
#include "io/input_error.h"

namespace ctvdb::io {

struct InflateStream::State {
  z_stream z{};
  std::vector<unsigned char> input = std::vector<unsigned char>(256 * 1024);
};

InflateStream::InflateStream(std::string path, std::int64_t offset, std::int64_t compressedBytes)
    : path_(std::move(path)), offset_(offset), compressedBytes_(compressedBytes), state_(std::make_unique<State>()) {
  const std::int64_t size = header::fileSize(path_);
  if (offset_ > size)
    throw InputError(path_, "truncated data: the compressed data should start at byte " + std::to_string(offset_) +
                                " but the file has " + std::to_string(size));
  if (compressedBytes_ < 0) compressedBytes_ = size - offset_;
  if (offset_ + compressedBytes_ > size)
    throw InputError(path_, "truncated data: " + std::to_string(compressedBytes_) + " compressed bytes expected, the file has " +
                                std::to_string(size - offset_));
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) throw InputError(path_, std::string("cannot open: ") + std::strerror(errno));
  // 15 + 32: accept zlib and gzip headers alike.
  if (inflateInit2(&state_->z, 15 + 32) != Z_OK) {
    std::fclose(file_);
    throw InputError(path_, "cannot start zlib");
  }
  rewind();
}

InflateStream::~InflateStream() {
  inflateEnd(&state_->z);
  if (file_) std::fclose(file_);
}

void InflateStream::rewind() {
  if (fseeko(file_, static_cast<off_t>(offset_), SEEK_SET) != 0)
    throw InputError(path_, std::string("cannot seek: ") + std::strerror(errno));
  inflateReset(&state_->z);
  state_->z.next_in = state_->input.data();
  state_->z.avail_in = 0;
  inputLeft_ = compressedBytes_;
  produced_ = 0;
  ended_ = false;
}

void InflateStream::fillInput() {
  z_stream& z = state_->z;
  // Keep unread bytes (needed to look at a following gzip header) and append after them.
  std::memmove(state_->input.data(), z.next_in, z.avail_in);
  z.next_in = state_->input.data();
  const std::size_t room = state_->input.size() - z.avail_in;
  const std::size_t want = static_cast<std::size_t>(std::min<std::int64_t>(static_cast<std::int64_t>(room), inputLeft_));
  if (want == 0) return;
  const std::size_t got = std::fread(state_->input.data() + z.avail_in, 1, want, file_);
  if (got != want && std::ferror(file_)) throw InputError(path_, std::string("read error: ") + std::strerror(errno));
  inputLeft_ = got == want ? inputLeft_ - static_cast<std::int64_t>(got) : 0;  // a shrinking file ends the input
  z.avail_in += static_cast<uInt>(got);
}

bool InflateStream::startNextGzipMember() {
  z_stream& z = state_->z;
  if (z.avail_in < 2) fillInput();
  if (z.avail_in < 2 || z.next_in[0] != 0x1f || z.next_in[1] != 0x8b) return false;  // trailing bytes: ignored
  inflateReset(&z);
  return true;
}

std::size_t InflateStream::inflateSome(unsigned char* out, std::size_t n) {
  z_stream& z = state_->z;
  if (ended_) return 0;
  if (z.avail_in == 0) fillInput();
  if (z.avail_in == 0)
    throw InputError(path_, "truncated data: the compressed stream ends after " + std::to_string(produced_) +
                                " decompressed bytes, before its end marker");
  z.next_out = out;
  z.avail_out = static_cast<uInt>(std::min<std::size_t>(n, std::numeric_limits<uInt>::max()));
  const uInt before = z.avail_out;
  const int rc = inflate(&z, Z_NO_FLUSH);
  const std::size_t made = before - z.avail_out;
  if (rc == Z_STREAM_END) {
    if (!startNextGzipMember()) ended_ = true;
  } else if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) {
    throw InputError(path_, std::string("corrupt compressed data: ") + (z.msg ? z.msg : "invalid stream") + " after " +
                                std::to_string(produced_ + static_cast<std::int64_t>(made)) + " decompressed bytes");
  } else if (rc == Z_MEM_ERROR) {
    throw InputError(path_, "out of memory while decompressing");
  } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
    throw InputError(path_, "corrupt compressed data (zlib error " + std::to_string(rc) + ")");
  }
  return made;
}

void InflateStream::read(void* dst, std::size_t n) {
  auto* out = static_cast<unsigned char*>(dst);
  std::size_t done = 0;
  while (done < n) {
    if (ended_)
      throw InputError(path_, "truncated data: the compressed stream holds only " +
                                  std::to_string(produced_ + static_cast<std::int64_t>(done)) + " bytes, " +
                                  std::to_string(produced_ + static_cast<std::int64_t>(n)) + " needed");
    done += inflateSome(out + done, n - done);
  }
  produced_ += static_cast<std::int64_t>(n);
}

void InflateStream::skip(std::int64_t n) {
  std::vector<unsigned char> scratch(static_cast<std::size_t>(std::min<std::int64_t>(n, 1 << 20)));
  while (n > 0) {
    const std::size_t chunk = static_cast<std::size_t>(std::min<std::int64_t>(n, static_cast<std::int64_t>(scratch.size())));
    read(scratch.data(), chunk);
    n -= static_cast<std::int64_t>(chunk);
  }
}

void InflateStream::expectEnd() {
  unsigned char probe = 0;
  while (!ended_) {
    if (inflateSome(&probe, 1) != 0)
      throw InputError(path_, "header and data sizes disagree: the compressed stream holds more than the " +
                                  std::to_string(produced_) + " bytes the header describes");
  }
}

namespace {

class CompressedSource final : public SliceSource {
 public:
  CompressedSource(const std::string& dataFile, const ScanInfo& info, std::int64_t offset, std::int64_t compressedBytes,
                   Endian endian, std::int64_t skipBytes)
      : path_(dataFile), info_(info), stream_(dataFile, offset, compressedBytes), skipBytes_(skipBytes),
        swap_(endian != hostEndian()) {}
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    const std::int64_t sliceBytes = info_.sliceBytes();
    // A stream cannot seek back: going back (z0 == 0 restarts) means inflating from the start.
    if (!started_ || z0 < nextZ_) {
      stream_.rewind();
      stream_.skip(skipBytes_);
      nextZ_ = 0;
      started_ = true;
    }
    if (z0 > nextZ_) stream_.skip((z0 - nextZ_) * sliceBytes);
    const std::size_t bytes = static_cast<std::size_t>(count * sliceBytes);
    stream_.read(dst, bytes);
    nextZ_ = z0 + count;
    if (swap_) swapBytes(dst, bytes / bytesPerVoxel(info_.type), bytesPerVoxel(info_.type));
    if (nextZ_ == info_.dims[2]) stream_.expectEnd();
  }

 private:
  std::string path_;
  ScanInfo info_;
  InflateStream stream_;
  std::int64_t skipBytes_;
  bool swap_;
  std::int64_t nextZ_ = 0;
  bool started_ = false;
};

class SlabFilesSource final : public SliceSource {
 public:
  SlabFilesSource(std::string header, ScanInfo info, std::vector<std::string> files, std::vector<std::int64_t> counts,
                  SlabOpener open)
      : header_(std::move(header)), info_(info), files_(std::move(files)), counts_(std::move(counts)), open_(std::move(open)) {
    std::int64_t z = 0;
    for (const std::int64_t c : counts_) {
      starts_.push_back(z);
      z += c;
    }
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return header_; }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    auto* out = static_cast<unsigned char*>(dst);
    while (count > 0) {
      const auto index = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), z0) - starts_.begin() - 1);
      const std::int64_t local = z0 - starts_[index];
      const std::int64_t n = std::min(count, counts_[index] - local);
      if (!current_ || index != currentIndex_) {
        current_.reset();  // close the previous file first: only one is open at a time
        ScanInfo slab = info_;
        slab.dims[2] = counts_[index];
        current_ = open_(files_[index], slab);
        currentIndex_ = index;
      }
      current_->readSlices(local, n, out);
      out += n * info_.sliceBytes();
      z0 += n;
      count -= n;
    }
  }

 private:
  std::string header_;
  ScanInfo info_;
  std::vector<std::string> files_;
  std::vector<std::int64_t> counts_, starts_;
  SlabOpener open_;
  SliceSourcePtr current_;
  std::size_t currentIndex_ = 0;
};

}  // namespace

SliceSourcePtr openCompressedData(const std::string& dataFile, const ScanInfo& info, std::int64_t offset,
                                  std::int64_t compressedBytes, Endian endian, std::int64_t skipBytes,
                                  const std::string& describedBy) {
  validateScanInfo(describedBy.empty() ? dataFile : describedBy, info);
  return std::make_unique<CompressedSource>(dataFile, info, offset, compressedBytes, endian, skipBytes);
}

SliceSourcePtr openSlabFiles(const std::string& header, const ScanInfo& info, const std::vector<std::string>& files,
                             SlabOpener open) {
  validateScanInfo(header, info);
  const auto count = static_cast<std::int64_t>(files.size());
  if (count == 0) throw InputError(header, "the data file list is empty");
  if (info.dims[2] % count != 0)
    throw InputError(header, "header and data sizes disagree: " + std::to_string(count) + " data files cannot split " +
                                 std::to_string(info.dims[2]) + " slices evenly");
  return openSlabFiles(header, info, files, std::vector<std::int64_t>(files.size(), info.dims[2] / count), std::move(open));
}

SliceSourcePtr openSlabFiles(const std::string& header, const ScanInfo& info, const std::vector<std::string>& files,
                             const std::vector<std::int64_t>& slices, SlabOpener open) {
  validateScanInfo(header, info);
  if (files.empty()) throw InputError(header, "the data file list is empty");
  std::int64_t total = 0;
  for (const std::int64_t n : slices) {
    if (n <= 0) throw InputError(header, "a data file of " + std::to_string(n) + " slices");
    if (__builtin_add_overflow(total, n, &total)) throw InputError(header, "the data files' slice counts overflow");
  }
  if (slices.size() != files.size() || total != info.dims[2])
    throw InputError(header, "header and data sizes disagree: the data files hold " + std::to_string(total) +
                                 " slices, the scan has " + std::to_string(info.dims[2]));
  for (const auto& f : files) header::fileSize(f);  // a missing file is an error now, not halfway through
  return std::make_unique<SlabFilesSource>(header, info, files, slices, std::move(open));
}

}  // namespace ctvdb::io
