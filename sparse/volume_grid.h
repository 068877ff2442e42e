// The grid behind a Volume, for sparse/ and gpu/ algorithms.
#pragma once
#include <memory>
#include <stdexcept>

#include "sparse/grid_types.h"
#include "sparse/slab_stats.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct Volume::Impl {
  openvdb::GridBase::Ptr grid;
  VolumeInfo info;
  // Whatever must live as long as the grid's delay-loaded leaves (readVolumeVdb: the thread that
  // gives the mapped file's touched pages back); empty for most volumes.
  std::shared_ptr<void> keepAlive;
  // Leaf statistics computed while the slabs were ingested (sparse/slab_stats.h), for the layers
  // they cover exactly; computeLeafStats takes them instead of a pass over the tree. Null for
  // most volumes (loaded from a .vdb, float scans, --air).
  std::shared_ptr<const LayerStats> streamedStats;
};

// Calls f(grid) with the typed grid (UInt8Grid, UInt16Grid or FloatGrid) and returns its result.
template <typename F>
decltype(auto) visitGrid(const Volume& volume, F&& f) {
  const auto& impl = volume.impl();
  switch (impl.info.storage) {
    case StorageType::UInt8: return f(static_cast<const UInt8Grid&>(*impl.grid));
    case StorageType::UInt16: return f(static_cast<const UInt16Grid&>(*impl.grid));
    case StorageType::Float: return f(static_cast<const FloatGrid&>(*impl.grid));
  }
  throw std::logic_error("unknown storage type");
}

}  // namespace ctvdb::sparse
