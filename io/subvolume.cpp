#include "io/subvolume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "io/input_error.h"

namespace ctvdb::io {
namespace {

std::string boxString(const IndexBox& b) {
  std::string s;
  for (int a = 0; a < 3; ++a) s += std::to_string(b.lo[a]) + " ";
  for (int a = 0; a < 3; ++a) s += std::to_string(b.hi[a]) + (a < 2 ? " " : "");
  return s;
}

// The voxels whose centres origin + i * spacing lie in [x0, x1] (a tolerance of 1e-9 voxels, so a
// box drawn exactly through centres keeps them).
IndexBox worldBox(const ScanInfo& info, const std::array<double, 6>& w) {
  IndexBox b;
  for (int a = 0; a < 3; ++a) {
    const double lo = (w[a] - info.origin[a]) / info.spacing[a];
    const double hi = (w[a + 3] - info.origin[a]) / info.spacing[a];
    b.lo[a] = static_cast<std::int64_t>(std::ceil(lo - 1e-9));
    b.hi[a] = static_cast<std::int64_t>(std::floor(hi + 1e-9));
  }
  return b;
}

template <typename T>
void accumulate(const T* slice, const ScanInfo& in, const IndexBox& box, int n, std::int64_t outX, double* sum) {
  for (std::int64_t y = box.lo[1]; y <= box.hi[1]; ++y) {
    const T* row = slice + y * in.dims[0];
    double* out = sum + ((y - box.lo[1]) / n) * outX;
    for (std::int64_t x = box.lo[0]; x <= box.hi[0]; ++x) out[(x - box.lo[0]) / n] += static_cast<double>(row[x]);
  }
}

// The mean of `count` voxels whose sum is `s`: integers rounded half up, exactly.
template <typename T>
T mean(double s, std::int64_t count) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(s / static_cast<double>(count));
  } else {
    const auto sum = static_cast<std::int64_t>(s);  // exact: |sum| < 2^53 for any block of 16-bit voxels
    const std::int64_t num = 2 * sum + count, den = 2 * count;
    const std::int64_t q = num / den - ((num % den != 0) && (num < 0) ? 1 : 0);  // floor division
    return static_cast<T>(q);
  }
}

class SubvolumeSource final : public SliceSource {
 public:
  SubvolumeSource(SliceSourcePtr in, const IndexBox& box, int n) : in_(std::move(in)), box_(box), n_(n) {
    const ScanInfo& src = in_->info();
    info_ = src;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t size = box.hi[a] - box.lo[a] + 1;
      info_.dims[a] = (size + n - 1) / n;
      info_.spacing[a] = src.spacing[a] * n;
      info_.origin[a] = src.origin[a] + (static_cast<double>(box.lo[a]) + (n - 1) / 2.0) * src.spacing[a];
    }
    info_.subvolume = describeSubvolume(box, n);
    slice_.resize(static_cast<std::size_t>(src.sliceBytes()));
    sum_.resize(static_cast<std::size_t>(info_.sliceVoxels()));
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return in_->path(); }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    auto* out = static_cast<unsigned char*>(dst);
    for (std::int64_t k = 0; k < count; ++k) readSlice(z0 + k, out + k * info_.sliceBytes());
  }

 private:
  void readSlice(std::int64_t k, unsigned char* dst) {
    switch (info_.type) {
      case VoxelType::UInt8: return readTyped<std::uint8_t>(k, dst);
      case VoxelType::Int16: return readTyped<std::int16_t>(k, dst);
      case VoxelType::UInt16: return readTyped<std::uint16_t>(k, dst);
      case VoxelType::Float32: return readTyped<float>(k, dst);
    }
  }

  template <typename T>
  void readTyped(std::int64_t k, unsigned char* dst) {
    const std::int64_t z0 = box_.lo[2] + k * n_, z1 = std::min(z0 + n_ - 1, box_.hi[2]);
    const std::int64_t outX = info_.dims[0], outY = info_.dims[1];
    auto* out = reinterpret_cast<T*>(dst);
    if (n_ == 1) {  // a crop only: copy the rows
      in_->readSlices(z0, 1, slice_.data());
      const auto* s = reinterpret_cast<const T*>(slice_.data());
      for (std::int64_t y = 0; y < outY; ++y)
        std::memcpy(out + y * outX, s + (box_.lo[1] + y) * in_->info().dims[0] + box_.lo[0], outX * sizeof(T));
      return;
    }
    std::fill(sum_.begin(), sum_.end(), 0.0);
    for (std::int64_t z = z0; z <= z1; ++z) {
      in_->readSlices(z, 1, slice_.data());
      accumulate(reinterpret_cast<const T*>(slice_.data()), in_->info(), box_, n_, outX, sum_.data());
    }
    const std::int64_t nz = z1 - z0 + 1;
    for (std::int64_t y = 0; y < outY; ++y) {
      const std::int64_t ny = std::min<std::int64_t>(n_, box_.hi[1] - (box_.lo[1] + y * n_) + 1);
      for (std::int64_t x = 0; x < outX; ++x) {
        const std::int64_t nx = std::min<std::int64_t>(n_, box_.hi[0] - (box_.lo[0] + x * n_) + 1);
        out[y * outX + x] = mean<T>(sum_[static_cast<std::size_t>(y * outX + x)], nx * ny * nz);
      }
    }
  }

  SliceSourcePtr in_;
  IndexBox box_;
  int n_;
  ScanInfo info_;
  std::vector<unsigned char> slice_;
  std::vector<double> sum_;
};

}  // namespace

IndexBox subvolumeBox(const std::string& path, const ScanInfo& info, const Subvolume& sub) {
  if (sub.crop && sub.cropWorld) throw InputError(path, "--crop and --crop-world exclude each other");
  if (sub.downsample < 1) throw InputError(path, "--downsample must be 1 or more, got " + std::to_string(sub.downsample));
  IndexBox b;
  for (int a = 0; a < 3; ++a) b.hi[a] = info.dims[a] - 1;
  if (sub.crop) {
    const auto& c = *sub.crop;
    b.lo = {c[0], c[1], c[2]};
    b.hi = {c[3], c[4], c[5]};
  } else if (sub.cropWorld) {
    b = worldBox(info, *sub.cropWorld);
  }
  const char* option = sub.cropWorld ? "--crop-world" : "--crop";
  for (int a = 0; a < 3; ++a) {
    if (b.lo[a] > b.hi[a])
      throw InputError(path, std::string(option) + " keeps no voxels along " + "xyz"[a] + " (index box " + boxString(b) + ")");
    if (b.lo[a] < 0 || b.hi[a] >= info.dims[a])
      throw InputError(path, std::string(option) + " index box " + boxString(b) + " is outside the scan's 0 0 0 " +
                                 std::to_string(info.dims[0] - 1) + " " + std::to_string(info.dims[1] - 1) + " " +
                                 std::to_string(info.dims[2] - 1));
  }
  return b;
}

std::string describeSubvolume(const IndexBox& box, int downsample) {
  return "crop " + boxString(box) + ", downsample " + std::to_string(downsample);
}

SliceSourcePtr openSubvolume(SliceSourcePtr source, const Subvolume& sub) {
  if (!sub.active()) return source;
  const IndexBox box = subvolumeBox(source->path(), source->info(), sub);
  return std::make_unique<SubvolumeSource>(std::move(source), box, sub.downsample);
}

}  // namespace ctvdb::io
