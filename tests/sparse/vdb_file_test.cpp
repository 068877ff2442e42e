// Reading .vdb files that ctvdb did not write: errors name the file and the problem.
#include "sparse/vdb_file.h"

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <string>

#include "io/input_error.h"
#include "sparse/grid_types.h"
#include "sparse/vdb_write.h"
#include "tests/test_support.h"

namespace ctvdb::sparse {
namespace {

// Reads path and returns the InputError's problem ("" when it read).
std::string problemReading(const std::string& path) {
  try {
    readVolumeVdb(path);
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.problem();
  }
  return "";
}

// A "density" grid of ctvdb's uint8 type without ctvdb's metadata is refused by name (not taken
// for a foreign FloatGrid); one without any voxel too; a foreign FloatGrid reads.
TEST(VdbFile, ADensityGridWithoutMetadataIsNamedOrRead) {
  initializeGrids();
  test::TempDir tmp;
  auto bytes = UInt8Grid::create(0);
  bytes->setName("density");
  bytes->tree().setValueOn(openvdb::Coord(1, 2, 3), 7);
  writeGridsAtomically(tmp.file("u8.vdb"), openvdb::GridCPtrVec{bytes});
  EXPECT_EQ(problemReading(tmp.file("u8.vdb")), "the " + bytes->type() + " \"density\" has no ctvdb_dims metadata");

  auto empty = openvdb::FloatGrid::create(0.0f);
  empty->setName("density");
  writeGridsAtomically(tmp.file("empty.vdb"), openvdb::GridCPtrVec{empty});
  EXPECT_EQ(problemReading(tmp.file("empty.vdb")), "the FloatGrid \"density\" has no active voxels");

  auto floats = openvdb::FloatGrid::create(0.0f);
  floats->setName("other");
  floats->tree().setValueOn(openvdb::Coord(4, 5, 6), 2.5f);
  floats->tree().setValueOn(openvdb::Coord(5, 5, 6), 3.5f);
  writeGridsAtomically(tmp.file("float.vdb"), openvdb::GridCPtrVec{floats});
  const Volume v = readVolumeVdb(tmp.file("float.vdb"));
  EXPECT_EQ(v.info().scan.dims, (std::array<std::int64_t, 3>{2, 1, 1}));
  EXPECT_EQ(v.info().minValue, 2.5);
  EXPECT_EQ(v.info().maxValue, 3.5);
}

}  // namespace
}  // namespace ctvdb::sparse
