// A SliceSource over voxels already in memory (tests, small generated scans).
#pragma once
#include <cstring>
#include <string>
#include <vector>

#include "io/slice_source.h"

namespace ctvdb::io {

template <typename T>
class MemorySource final : public SliceSource {
 public:
  MemorySource(ScanInfo info, std::vector<T> voxels, std::string name = "<memory>")
      : info_(info), voxels_(std::move(voxels)), name_(std::move(name)) {}
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return name_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    const std::size_t n = static_cast<std::size_t>(info_.sliceVoxels() * count);
    std::memcpy(dst, voxels_.data() + z0 * info_.sliceVoxels(), n * sizeof(T));
  }

 private:
  ScanInfo info_;
  std::vector<T> voxels_;
  std::string name_;
};

}  // namespace ctvdb::io
