// A scan as a stream of Z slices. Every reader is a SliceSource; ingest pulls slabs from it,
// so no reader ever holds a dense copy of the whole scan.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "io/scan_info.h"

namespace ctvdb::io {

class SliceSource {
 public:
  virtual ~SliceSource() = default;
  virtual const ScanInfo& info() const = 0;
  // The file this scan came from, for messages.
  virtual const std::string& path() const = 0;
  // Reads `count` slices starting at z0 into dst, X fastest, then Y, then Z, as info().type in the
  // host's byte order. Callers ask for slices in increasing z order without gaps (streaming
  // sources may rely on it); z0 == 0 restarts. Throws InputError on truncated or corrupt data.
  virtual void readSlices(std::int64_t z0, std::int64_t count, void* dst) = 0;
  // True where readSlices may go back to any z0 at no more cost than the next slices (a file read
  // at an offset): a caller need not keep slices it will read again. Streams say false.
  virtual bool seekable() const { return false; }
};

using SliceSourcePtr = std::unique_ptr<SliceSource>;

}  // namespace ctvdb::io
