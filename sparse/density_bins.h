// d_bin of every stored value (sparse/histogram.h's definition): a table lookup a voxel for
// integer storage, the formula for float.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sparse/histogram.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

template <typename ValueT>
class DensityBins {
 public:
  explicit DensityBins(const VolumeInfo& info) : info_(info) {
    if constexpr (std::is_integral_v<ValueT>) {
      lut_.resize(std::size_t(1) << (8 * sizeof(ValueT)));
      for (std::size_t s = 0; s < lut_.size(); ++s)
        lut_[s] = static_cast<std::uint8_t>(densityBin(info.toValue(static_cast<double>(s)), info.minValue, info.maxValue));
    }
  }
  template <typename W>
  int operator()(W stored) const {
    if constexpr (std::is_integral_v<ValueT>) return lut_[static_cast<std::size_t>(stored)];
    else return densityBin(info_.toValue(static_cast<double>(stored)), info_.minValue, info_.maxValue);
  }

 private:
  VolumeInfo info_;
  std::vector<std::uint8_t> lut_;
};

}  // namespace ctvdb::sparse
