#include "io/flip_source.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace ctvdb::io {
namespace {

class FlipSource final : public SliceSource {
 public:
  FlipSource(SliceSourcePtr in, std::array<bool, 3> flip) : in_(std::move(in)), flip_(flip), info_(in_->info()) {
    for (int a = 0; a < 3; ++a)
      if (flip_[a]) info_.origin[a] -= static_cast<double>(info_.dims[a] - 1) * info_.spacing[a];
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return in_->path(); }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    auto* out = static_cast<unsigned char*>(dst);
    const std::int64_t bytes = info_.sliceBytes();
    if (!flip_[2]) in_->readSlices(z0, count, out);
    else
      for (std::int64_t k = count - 1; k >= 0; --k) in_->readSlices(info_.dims[2] - 1 - (z0 + k), 1, out + k * bytes);
    if (flip_[0] || flip_[1])
      for (std::int64_t k = 0; k < count; ++k) flipSlice(out + k * bytes);
  }

 private:
  void flipSlice(unsigned char* slice) const {
    const std::size_t bpv = bytesPerVoxel(info_.type);
    const std::int64_t nx = info_.dims[0], ny = info_.dims[1];
    const std::size_t row = static_cast<std::size_t>(nx) * bpv;
    if (flip_[1])
      for (std::int64_t y = 0; y < ny / 2; ++y)
        std::swap_ranges(slice + y * row, slice + (y + 1) * row, slice + (ny - 1 - y) * row);
    if (flip_[0])
      for (std::int64_t y = 0; y < ny; ++y) {
        unsigned char* r = slice + y * row;
        for (std::int64_t x = 0; x < nx / 2; ++x) std::swap_ranges(r + x * bpv, r + (x + 1) * bpv, r + (nx - 1 - x) * bpv);
      }
  }

  SliceSourcePtr in_;
  std::array<bool, 3> flip_;
  ScanInfo info_;
};

}  // namespace

SliceSourcePtr flipAxes(SliceSourcePtr source, std::array<bool, 3> flip) {
  if (!flip[0] && !flip[1] && !flip[2]) return source;
  return std::make_unique<FlipSource>(std::move(source), flip);
}

}  // namespace ctvdb::io
