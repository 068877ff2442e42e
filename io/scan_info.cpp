#include "io/scan_info.h"

#include <cmath>
#include <limits>

#include "io/input_error.h"

namespace ctvdb::io {

std::string dimsString(const std::array<std::int64_t, 3>& dims) {
  return std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
}

void validateScanInfo(const std::string& file, const ScanInfo& info) {
  constexpr std::int64_t kMaxDim = std::numeric_limits<std::int32_t>::max() - 8;
  for (int a = 0; a < 3; ++a) {
    if (info.dims[a] <= 0)
      throw InputError(file, "impossible dimensions " + dimsString(info.dims) + ": each must be at least 1");
    if (info.dims[a] > kMaxDim)
      throw InputError(file, "impossible dimensions " + dimsString(info.dims) + ": a dimension exceeds " +
                                 std::to_string(kMaxDim));
  }
  std::int64_t voxels = 0, bytes = 0;
  if (__builtin_mul_overflow(info.dims[0], info.dims[1], &voxels) ||
      __builtin_mul_overflow(voxels, info.dims[2], &voxels) ||
      __builtin_mul_overflow(voxels, static_cast<std::int64_t>(bytesPerVoxel(info.type)), &bytes))
    throw InputError(file, "impossible dimensions " + dimsString(info.dims) + ": the voxel count overflows");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(info.spacing[a]) || info.spacing[a] <= 0.0)
      throw InputError(file, "spacing must be finite and positive, got " + std::to_string(info.spacing[a]));
    if (!std::isfinite(info.origin[a])) throw InputError(file, "origin must be finite");
  }
}

}  // namespace ctvdb::io
