// Payload streams shared by the MetaImage and NRRD readers: zlib/gzip voxel data inflated
// incrementally, and scans split across several files (LIST / file name patterns).
#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/scan_info.h"
#include "io/slice_source.h"

namespace ctvdb::io {

// Inflates a zlib or gzip stream (auto-detected; concatenated gzip members are joined) from
// `path`, starting at byte `offset`, using at most `compressedBytes` input bytes (-1: to the end of
// the file). Holds only the zlib state and a small input buffer. Throws InputError naming `path`:
// "truncated data" if the stream ends early, "corrupt compressed data" on a bad stream.
class InflateStream {
 public:
  InflateStream(std::string path, std::int64_t offset, std::int64_t compressedBytes);
  ~InflateStream();
  InflateStream(const InflateStream&) = delete;
  InflateStream& operator=(const InflateStream&) = delete;

  // Fills exactly n bytes of dst.
  void read(void* dst, std::size_t n);
  // Reads and throws away n bytes.
  void skip(std::int64_t n);
  // Throws "header and data sizes disagree" if the stream holds more output than was read, and
  // "truncated data" if it stops before its end marker.
  void expectEnd();
  // Starts over from the first byte.
  void rewind();
  std::int64_t produced() const { return produced_; }

 private:
  struct State;
  void fillInput();
  bool startNextGzipMember();
  // One inflate call into [out, out+n); returns the bytes produced.
  std::size_t inflateSome(unsigned char* out, std::size_t n);

  std::string path_;
  std::int64_t offset_;
  std::int64_t compressedBytes_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<State> state_;
  std::int64_t inputLeft_ = 0;  // compressed bytes not yet read from the file
  std::int64_t produced_ = 0;   // decompressed bytes handed out or skipped
  bool ended_ = false;          // saw the end of the last stream member
};

// A SliceSource over compressed voxels. `skipBytes` are thrown away from the decompressed stream
// before the voxels (NRRD's byte skip for gzip). `describedBy` names the header, for messages.
SliceSourcePtr openCompressedData(const std::string& dataFile, const ScanInfo& info, std::int64_t offset,
                                  std::int64_t compressedBytes, Endian endian, std::int64_t skipBytes = 0,
                                  const std::string& describedBy = "");

// Opens one file of a multi-file scan, described by `slabInfo` (dims[2] = slices in that file).
using SlabOpener = std::function<SliceSourcePtr(const std::string& file, const ScanInfo& slabInfo)>;

// A scan whose Z slices are spread over `files` in order, each holding the same number of slices
// (info.dims[2] / files.size(), which must divide evenly). Every file must exist now; each is
// opened only when its slices are read, so only one file is open at a time.
SliceSourcePtr openSlabFiles(const std::string& header, const ScanInfo& info, const std::vector<std::string>& files,
                             SlabOpener open);
// The same with `slices[i]` slices in files[i] (they must add up to info.dims[2]).
SliceSourcePtr openSlabFiles(const std::string& header, const ScanInfo& info, const std::vector<std::string>& files,
                             const std::vector<std::int64_t>& slices, SlabOpener open);

}  // namespace ctvdb::io
