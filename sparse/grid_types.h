// The OpenVDB grid types ctvdb stores scans in. Only sparse/ and gpu/ sources include this.
// UInt8Grid and UInt16Grid are not standard: files meant for other tools use FloatGrid.
#pragma once
#include <openvdb/openvdb.h>

namespace ctvdb::sparse {

using UInt8Tree = openvdb::tree::Tree4<std::uint8_t, 5, 4, 3>::Type;
using UInt16Tree = openvdb::tree::Tree4<std::uint16_t, 5, 4, 3>::Type;
using UInt8Grid = openvdb::Grid<UInt8Tree>;
using UInt16Grid = openvdb::Grid<UInt16Tree>;
using openvdb::FloatGrid;

// openvdb::initialize() plus the registration of UInt8Grid and UInt16Grid. Idempotent.
void initializeGrids();

}  // namespace ctvdb::sparse
