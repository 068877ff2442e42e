// The OpenVDB grid types ctvdb stores scans in. Only sparse/ and gpu/ sources include this.
// UInt8Grid and UInt16Grid are not standard: files meant for other tools use FloatGrid.
#pragma once
#include <openvdb/openvdb.h>

#include "sparse/leaf_layout.h"

namespace ctvdb::sparse {

using UInt8Tree = openvdb::tree::Tree4<std::uint8_t, 5, 4, 3>::Type;
using UInt16Tree = openvdb::tree::Tree4<std::uint16_t, 5, 4, 3>::Type;
using UInt8Grid = openvdb::Grid<UInt8Tree>;
using UInt16Grid = openvdb::Grid<UInt16Tree>;
using openvdb::FloatGrid;

// The leaves are the 8^3 blocks that sparse/leaf_layout.h spells out (>> 3, & 7, 512).
template <typename TreeT>
constexpr bool hasCtvdbLeaves() {
  using LeafT = typename TreeT::LeafNodeType;
  return LeafT::LOG2DIM == kLeafLog2 && LeafT::DIM == kLeafDim && LeafT::SIZE == kLeafVoxels;
}
static_assert(hasCtvdbLeaves<UInt8Tree>() && hasCtvdbLeaves<UInt16Tree>() && hasCtvdbLeaves<openvdb::FloatTree>(),
              "ctvdb's trees have 8^3 leaves");

// openvdb::initialize() plus the registration of UInt8Grid and UInt16Grid. Idempotent.
void initializeGrids();

}  // namespace ctvdb::sparse
