// The 1D panel model: control points added, dragged, deleted and coloured; presets, files.
#include <gtest/gtest.h>

#include "io/input_error.h"
#include "tests/test_support.h"
#include "ui/panel/tf1d_editor.h"

namespace ctvdb::panel {
namespace {

void click(Tf1dEditor& e, Point p, MouseButton b = MouseButton::Left) {
  e.mouseDown(p, b);
  e.mouseUp(p);
}

TEST(Tf1dEditor, ClickingAddsPointsSortedWithTheFunctionsColour) {
  Tf1dEditor e;
  click(e, {0.5, 0.25});
  ASSERT_EQ(e.tf().points.size(), 1u);
  EXPECT_EQ(e.tf().points[0].rgba, (std::array<double, 4>{1, 1, 1, 0.25})) << "white on an empty function";
  e.setColour(0, {1, 0, 0, 0.25});
  click(e, {0.2, 0.75});
  click(e, {0.8, 0.0});
  ASSERT_EQ(e.tf().points.size(), 3u);
  EXPECT_DOUBLE_EQ(e.tf().points[0].x, 0.2);
  EXPECT_DOUBLE_EQ(e.tf().points[1].x, 0.5);
  EXPECT_DOUBLE_EQ(e.tf().points[2].x, 0.8);
  EXPECT_EQ(e.tf().points[0].rgba, (std::array<double, 4>{1, 0, 0, 0.75})) << "the colour at t, the clicked alpha";
  EXPECT_EQ(e.selected(), 2);
  EXPECT_FALSE(e.takeColourRequest()) << "adding is not a colour click";
}

TEST(Tf1dEditor, DraggingMovesAPointBetweenItsNeighbours) {
  Tf1dEditor e;
  e.addPoint(0.2, {1, 1, 1, 0.5});
  e.addPoint(0.5, {1, 1, 1, 0.5});
  e.addPoint(0.8, {1, 1, 1, 0.5});
  const auto v = e.version();
  EXPECT_EQ(e.hitTest({0.505, 0.52}), 1);
  e.mouseDown({0.505, 0.52}, MouseButton::Left);
  e.mouseMove({0.6, 0.9});
  e.mouseUp({0.6, 0.9});
  EXPECT_NEAR(e.tf().points[1].x, 0.595, 1e-12);
  EXPECT_NEAR(e.tf().points[1].rgba[3], 0.88, 1e-12);
  EXPECT_GT(e.version(), v);
  e.mouseDown({0.595, 0.88}, MouseButton::Left);
  e.mouseMove({0.99, 2.0});
  e.mouseUp({0.99, 2.0});
  EXPECT_DOUBLE_EQ(e.tf().points[1].x, 0.8) << "stops at the next point";
  EXPECT_DOUBLE_EQ(e.tf().points[1].rgba[3], 1.0);
  EXPECT_FALSE(e.takeColourRequest());
}

TEST(Tf1dEditor, ClickOnAPointAsksForItsColourAndRightClickDeletes) {
  Tf1dEditor e;
  e.addPoint(0.3, {0, 0, 1, 0.4});
  e.addPoint(0.6, {0, 1, 0, 0.4});
  click(e, {0.6, 0.4});
  EXPECT_EQ(e.takeColourRequest(), std::optional<int>(1));
  EXPECT_EQ(e.tf().points.size(), 2u) << "a click on a point adds none";
  click(e, {0.3, 0.41}, MouseButton::Right);
  ASSERT_EQ(e.tf().points.size(), 1u);
  EXPECT_DOUBLE_EQ(e.tf().points[0].x, 0.6);
  click(e, {0.1, 0.9}, MouseButton::Right);
  EXPECT_EQ(e.tf().points.size(), 1u) << "right click on nothing";
}

TEST(Tf1dEditor, PresetsFilesAndValueSpace) {
  test::TempDir dir;
  Tf1dEditor e;
  e.applyPreset("pores");
  const auto preset = io::transferFunctionPreset("pores");
  ASSERT_EQ(e.tf().points.size(), preset.points.size());
  EXPECT_THROW(e.applyPreset("nope"), std::invalid_argument);
  e.save(dir.file("a.tf1d"));
  Tf1dEditor f;
  f.load(dir.file("a.tf1d"));
  ASSERT_EQ(f.tf().points.size(), preset.points.size());
  for (std::size_t i = 0; i < preset.points.size(); ++i) EXPECT_DOUBLE_EQ(f.tf().points[i].x, e.tf().points[i].x);
  test::writeText(dir.file("bad.tf1d"), "ctvdb-tf1d 1\npoint 0.5 1 1\n");
  EXPECT_THROW(f.load(dir.file("bad.tf1d")), io::InputError);
  EXPECT_EQ(f.tf().points.size(), preset.points.size()) << "unchanged by a broken file";
  // A function in scan values is edited normalized.
  io::TransferFunction1D values;
  values.space = io::TransferFunction1D::Space::Values;
  values.points = {{1000, {1, 1, 1, 1}}, {3000, {1, 1, 1, 0}}};
  Tf1dEditor g(values, 1000, 5000);
  EXPECT_EQ(g.tf().space, io::TransferFunction1D::Space::Normalized);
  EXPECT_DOUBLE_EQ(g.tf().points[1].x, 0.5);
  EXPECT_EQ(g.lookupTable().size(), 256u);
}

}  // namespace
}  // namespace ctvdb::panel
