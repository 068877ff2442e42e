// A standard FloatGrid with the values as read ((stored - offset) * scale) of a grid in ctvdb's storage
// type: same topology, tiles and transform. For files meant for other tools.
#pragma once
#include <openvdb/openvdb.h>

namespace ctvdb::sparse {

template <typename GridT>
openvdb::FloatGrid::Ptr floatGridAsRead(const GridT& grid, double offset, double scale = 1.0) {
  auto tree = std::make_shared<openvdb::FloatTree>(
      grid.tree(), static_cast<float>((static_cast<double>(grid.background()) - offset) * scale), openvdb::TopologyCopy());
  // The topology copy visits values in the same order as the source.
  auto src = grid.tree().cbeginValueAll();
  for (auto dst = tree->beginValueAll(); dst && src; ++dst, ++src)
    dst.setValue(static_cast<float>((static_cast<double>(*src) - offset) * scale));
  auto out = openvdb::FloatGrid::create(tree);
  out->setTransform(grid.transform().copy());
  out->setGridClass(openvdb::GRID_FOG_VOLUME);
  out->setName(grid.getName());
  return out;
}

}  // namespace ctvdb::sparse
