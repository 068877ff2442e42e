// The grids behind an LhVolume, for sparse/ and gpu/ algorithms: two trees of the scan's storage
// type (stored values, the density's offset), the density's topology plus leaves for the
// non-flat tiles whose values changed.
#pragma once
#include <array>
#include <stdexcept>

#include "sparse/grid_types.h"
#include "sparse/lh.h"

namespace ctvdb::sparse {

struct LhVolume::Impl {
  openvdb::GridBase::Ptr first, second;  // UInt8Grid, UInt16Grid or FloatGrid, like the density
  StorageType storage = StorageType::UInt16;
  double offset = 0.0;  // as read = (stored - offset) * scale
  double scale = 1.0;
  std::array<std::int64_t, 3> dims{0, 0, 0};
  std::vector<std::uint64_t> histogram;
  double threshold = 0.0, stepSize = 0.0;
  int maxSteps = 0;
  std::int64_t traced = 0, limited = 0;
};

// Calls f(firstGrid, secondGrid) with the typed grids and returns its result.
template <typename F>
decltype(auto) visitLhGrids(const LhVolume& lh, F&& f) {
  const auto& impl = lh.impl();
  switch (impl.storage) {
    case StorageType::UInt8:
      return f(static_cast<const UInt8Grid&>(*impl.first), static_cast<const UInt8Grid&>(*impl.second));
    case StorageType::UInt16:
      return f(static_cast<const UInt16Grid&>(*impl.first), static_cast<const UInt16Grid&>(*impl.second));
    case StorageType::Float:
      return f(static_cast<const FloatGrid&>(*impl.first), static_cast<const FloatGrid&>(*impl.second));
  }
  throw std::logic_error("unknown storage type");
}

}  // namespace ctvdb::sparse
