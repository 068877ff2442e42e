#include "sparse/volume.h"

#include <mutex>

#include "sparse/volume_grid.h"

namespace ctvdb::sparse {

const char* toString(StorageType type) {
  switch (type) {
    case StorageType::UInt8: return "uint8";
    case StorageType::UInt16: return "uint16";
    case StorageType::Float: return "float";
  }
  return "?";
}

void initializeGrids() {
  static std::once_flag once;
  std::call_once(once, [] {
    openvdb::initialize();
    if (!UInt8Grid::isRegistered()) UInt8Grid::registerGrid();
    if (!UInt16Grid::isRegistered()) UInt16Grid::registerGrid();
  });
}

Volume::Volume() : impl_(std::make_shared<Impl>()) {}
Volume::Volume(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
Volume::~Volume() = default;
Volume::Volume(const Volume&) = default;
Volume& Volume::operator=(const Volume&) = default;

const VolumeInfo& Volume::info() const { return impl_->info; }

std::int64_t Volume::leafCount() const {
  return visitGrid(*this, [](const auto& g) { return static_cast<std::int64_t>(g.tree().leafCount()); });
}

std::int64_t Volume::tileBlockCount() const {
  return visitGrid(*this, [](const auto& g) {
    using TreeT = typename std::decay_t<decltype(g)>::TreeType;
    std::int64_t blocks = 0;
    auto it = g.tree().cbeginValueOn();
    it.setMaxDepth(TreeT::ValueOnCIter::LEAF_DEPTH - 1);
    for (; it; ++it) blocks += static_cast<std::int64_t>(it.getVoxelCount() / kLeafVoxels);
    return blocks;
  });
}

std::int64_t Volume::blockCount() const {
  const auto& d = scan().dims;
  return ((d[0] + 7) / 8) * ((d[1] + 7) / 8) * ((d[2] + 7) / 8);
}

std::int64_t Volume::memoryBytes() const {
  // A delay-loaded leaf (a ctvdb .vdb) counts as it will be once loaded, not as its file record.
  return visitGrid(*this, [](const auto& g) {
    std::int64_t bytes = static_cast<std::int64_t>(g.memUsage());
    for (auto leaf = g.tree().cbeginLeaf(); leaf; ++leaf)
      bytes += static_cast<std::int64_t>(leaf->memUsageIfLoaded()) - static_cast<std::int64_t>(leaf->memUsage());
    return bytes;
  });
}

std::int64_t Volume::denseBytes() const { return scan().totalBytes(); }

double Volume::background() const {
  return visitGrid(*this, [this](const auto& g) { return info().toValue(static_cast<double>(g.background())); });
}

double Volume::value(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const openvdb::Coord ijk(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
  return visitGrid(*this, [&](const auto& g) { return info().toValue(static_cast<double>(g.tree().getValue(ijk))); });
}

}  // namespace ctvdb::sparse
