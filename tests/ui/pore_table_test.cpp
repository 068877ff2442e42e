// The pore table: sorting by any column (stable, ties by id), the size filter, the selection.
#include <gtest/gtest.h>

#include "ui/panel/pore_table.h"

namespace ctvdb::panel {
namespace {

sparse::Pore pore(int id, double diameter, std::int64_t voxels, double x) {
  sparse::Pore p;
  p.id = id;
  p.equivalentDiameter = diameter;
  p.voxels = voxels;
  p.volume = static_cast<double>(voxels) * 0.125;
  p.centroidWorld = {x, -x, 2 * x};
  p.surfaceArea = diameter * 3;
  p.sphericity = 1.0 / id;
  p.meanDensity = 100.0 + id;
  p.distanceToSurface = 10.0 - id;
  return p;
}

std::vector<int> ids(const PoreTable& t) {
  std::vector<int> out;
  for (int r = 0; r < static_cast<int>(t.rows().size()); ++r) out.push_back(t.row(r).id);
  return out;
}

// Shuffled input with ties in voxels (ids 2, 4 and 5 have 30 voxels).
std::vector<sparse::Pore> sample() {
  return {pore(4, 3.0, 30, 5), pore(1, 1.0, 10, 9), pore(5, 2.5, 30, 1), pore(3, 4.0, 50, 3), pore(2, 2.0, 30, 7)};
}

TEST(PoreTable, SortsByEveryColumnBothWaysWithTiesById) {
  PoreTable t(sample());
  EXPECT_EQ(ids(t), (std::vector<int>{1, 2, 3, 4, 5})) << "by id by default";
  t.sortBy(PoreColumn::Voxels, true);
  EXPECT_EQ(ids(t), (std::vector<int>{1, 2, 4, 5, 3}));
  t.sortBy(PoreColumn::Voxels, false);
  EXPECT_EQ(ids(t), (std::vector<int>{3, 2, 4, 5, 1})) << "ties stay by id ascending";
  t.sortBy(PoreColumn::EquivalentDiameter, false);
  EXPECT_EQ(ids(t), (std::vector<int>{3, 4, 5, 2, 1}));
  t.sortBy(PoreColumn::CentroidY, true);  // -x
  EXPECT_EQ(ids(t), (std::vector<int>{1, 2, 4, 3, 5}));
  for (int c = 0; c < kPoreColumnCount; ++c)
    for (bool asc : {true, false}) {
      const auto column = static_cast<PoreColumn>(c);
      t.sortBy(column, asc);
      for (int r = 1; r < static_cast<int>(t.rows().size()); ++r) {
        const double a = columnValue(t.row(r - 1), column), b = columnValue(t.row(r), column);
        EXPECT_TRUE(asc ? a <= b : a >= b) << toString(column);
        if (a == b) { EXPECT_LT(t.row(r - 1).id, t.row(r).id); }
      }
      PoreColumn back;
      ASSERT_TRUE(parsePoreColumn(toString(column), &back));
      EXPECT_EQ(back, column);
    }
  // The order does not depend on the input order.
  auto reversed = sample();
  std::reverse(reversed.begin(), reversed.end());
  PoreTable u(reversed);
  u.sortBy(PoreColumn::Voxels, false);
  t.sortBy(PoreColumn::Voxels, false);
  EXPECT_EQ(ids(u), ids(t));
}

TEST(PoreTable, HeaderClicksToggleTheDirection) {
  PoreTable t(sample());
  t.clickHeader(PoreColumn::Volume);
  EXPECT_TRUE(t.ascending());
  t.clickHeader(PoreColumn::Volume);
  EXPECT_FALSE(t.ascending());
  EXPECT_EQ(t.row(0).id, 3);
  t.clickHeader(PoreColumn::Sphericity);
  EXPECT_EQ(t.sortColumn(), PoreColumn::Sphericity);
  EXPECT_TRUE(t.ascending());
}

TEST(PoreTable, FiltersByDiameterAndKeepsAVisibleSelection) {
  PoreTable t(sample());
  ASSERT_TRUE(t.selectId(4));
  t.setDiameterFilter(2.0, 3.0);
  EXPECT_EQ(ids(t), (std::vector<int>{2, 4, 5})) << "bounds inclusive";
  EXPECT_EQ(t.selectedId(), 4);
  EXPECT_EQ(t.selectedRow(), 1);
  t.setDiameterFilter(3.5, -1);
  EXPECT_EQ(ids(t), (std::vector<int>{3}));
  EXPECT_EQ(t.selectedId(), 0) << "hidden by the filter";
  EXPECT_EQ(t.selected(), nullptr);
  EXPECT_FALSE(t.selectId(1)) << "not visible";
  const sparse::Pore& p = t.selectRow(0);
  EXPECT_EQ(p.id, 3);
  EXPECT_DOUBLE_EQ(t.selected()->centroidWorld[0], 3);
  EXPECT_THROW(t.selectRow(1), std::out_of_range);
  t.setDiameterFilter(-1, -1);
  EXPECT_EQ(t.rows().size(), 5u);
}

}  // namespace
}  // namespace ctvdb::panel
