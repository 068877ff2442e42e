#include "sparse/vdb_write.h"

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <sys/stat.h>

#include <memory>
#include <string>
#include <vector>

#include "io/input_error.h"
#include "sparse/grid_types.h"
#include "tests/test_support.h"

namespace ctvdb {
namespace {

openvdb::FloatGrid::Ptr sphereGrid(const std::string& name, float radius) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  for (int z = -20; z <= 20; ++z)
    for (int y = -20; y <= 20; ++y)
      for (int x = -20; x <= 20; ++x)
        if (x * x + y * y + z * z <= radius * radius) acc.setValueOn(openvdb::Coord(x, y, z), radius - float(x));
  grid->setName(name);
  return grid;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// Grids made in turn give the file the grids written at once give, byte for byte, and each grid
// is let go of before the next is made.
TEST(VdbWrite, GridsMadeInTurnMatchTheGridsWrittenAtOnce) {
  sparse::initializeGrids();
  test::TempDir tmp;
  sparse::writeGridsAtomically(tmp.file("once.vdb"), openvdb::GridCPtrVec{sphereGrid("a", 12.5f), sphereGrid("b", 17.0f)});

  std::weak_ptr<const openvdb::GridBase> first;
  bool firstGoneWhenSecondMade = false;
  const std::vector<sparse::GridMaker> makers{
      [&] {
        openvdb::GridBase::ConstPtr g = sphereGrid("a", 12.5f);
        first = g;
        return g;
      },
      [&] {
        firstGoneWhenSecondMade = first.expired();
        return openvdb::GridBase::ConstPtr(sphereGrid("b", 17.0f));
      }};
  sparse::writeGridsAtomically(tmp.file("turn.vdb"), makers);
  EXPECT_TRUE(firstGoneWhenSecondMade);
  const auto once = test::readBytes(tmp.file("once.vdb"));
  EXPECT_GT(once.size(), 4096u);
  EXPECT_EQ(test::readBytes(tmp.file("turn.vdb")), once);
}

// Two grids of one name would be renamed by OpenVDB's writer; made in turn they are refused,
// with no file left behind.
TEST(VdbWrite, GridsMadeInTurnMustHaveUniqueNames) {
  sparse::initializeGrids();
  test::TempDir tmp;
  const std::vector<sparse::GridMaker> makers{[] { return openvdb::GridBase::ConstPtr(sphereGrid("a", 5.0f)); },
                                              [] { return openvdb::GridBase::ConstPtr(sphereGrid("a", 6.0f)); }};
  EXPECT_THROW(sparse::writeGridsAtomically(tmp.file("same.vdb"), makers), io::OutputError);
  EXPECT_FALSE(exists(tmp.file("same.vdb")));
}

}  // namespace
}  // namespace ctvdb
