// d_bin of every stored value (sparse/histogram.h's definition): a table lookup a voxel for
// integer storage, the formula for float.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sparse/histogram.h"

namespace ctvdb::sparse {

template <typename ValueT>
class DensityBins {
 public:
  DensityBins(double offset, double vmin, double vmax) : offset_(offset), vmin_(vmin), vmax_(vmax) {
    if constexpr (std::is_integral_v<ValueT>) {
      lut_.resize(std::size_t(1) << (8 * sizeof(ValueT)));
      for (std::size_t s = 0; s < lut_.size(); ++s)
        lut_[s] = static_cast<std::uint8_t>(densityBin(static_cast<double>(s) - offset, vmin, vmax));
    }
  }
  template <typename W>
  int operator()(W stored) const {
    if constexpr (std::is_integral_v<ValueT>) return lut_[static_cast<std::size_t>(stored)];
    else return densityBin(static_cast<double>(stored) - offset_, vmin_, vmax_);
  }

 private:
  double offset_, vmin_, vmax_;
  std::vector<std::uint8_t> lut_;
};

}  // namespace ctvdb::sparse
