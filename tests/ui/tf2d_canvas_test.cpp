// The 2D panel's canvas model: placing, moving, resizing, shared edges, snapping, z-order,
// deletion, wheel alpha, colour requests, zoom and the canvas's own hotkeys.
#include <gtest/gtest.h>

#include "io/input_error.h"
#include "tests/test_support.h"
#include "ui/panel/tf2d_canvas.h"

namespace ctvdb::panel {
namespace {

using io::Widget;
using io::WidgetKind;

constexpr std::array<double, 4> kGrey{0.5, 0.5, 0.5, 0.5};

void click(Tf2dCanvas& c, Point p, MouseButton b = MouseButton::Left, bool shift = false) {
  c.mouseDown(p, b, shift);
  c.mouseUp(p);
}

void drag(Tf2dCanvas& c, Point from, Point to, bool shift = false, int steps = 4) {
  c.mouseDown(from, MouseButton::Left, shift);
  for (int i = 1; i <= steps; ++i)
    c.mouseMove({from.x + (to.x - from.x) * i / steps, from.y + (to.y - from.y) * i / steps}, shift);
  c.mouseUp(to);
}

Tf2dCanvas twoSolids(double ax, double aw, double bx, double bw, double by = 50) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, ax, 50, aw, 50, kGrey));
  c.addWidget(Widget::make(WidgetKind::Solid, bx, by, bw, 50, kGrey));
  return c;
}

TEST(Tf2dCanvas, LeftClickPlacesEachWidgetKindCentredWhiteAndOpaque) {
  for (WidgetKind kind : {WidgetKind::Solid, WidgetKind::Peak, WidgetKind::Gauss, WidgetKind::Free}) {
    Tf2dCanvas c;
    c.setTool(kind);
    const auto v0 = c.version();
    click(c, {100, 120});
    ASSERT_EQ(c.tf().widgets.size(), 1u);
    const Widget& w = c.tf().widgets[0];
    EXPECT_EQ(w.kind, kind);
    EXPECT_DOUBLE_EQ(w.x, 100 - Tf2dCanvas::kDefaultSize / 2);
    EXPECT_DOUBLE_EQ(w.y, 120 - Tf2dCanvas::kDefaultSize / 2);
    EXPECT_DOUBLE_EQ(w.w, Tf2dCanvas::kDefaultSize);
    EXPECT_DOUBLE_EQ(w.h, Tf2dCanvas::kDefaultSize);
    for (const auto& rgba : w.rgba) EXPECT_EQ(rgba, (std::array<double, 4>{1, 1, 1, 1}));
    EXPECT_EQ(c.selected(), 0);
    EXPECT_GT(c.version(), v0);
    EXPECT_FALSE(c.takeColourRequest()) << "placing is not a colour click";
    EXPECT_EQ(c.dragKind(), DragKind::None);
  }
}

TEST(Tf2dCanvas, PlacementIsClampedToTheCanvasButAGaussMayLeaveItUpToItsCentre) {
  Tf2dCanvas c;
  click(c, {3, 250});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 0);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y, 256 - Tf2dCanvas::kDefaultSize);
  c.setTool(WidgetKind::Gauss);
  click(c, {3, 10});
  ASSERT_EQ(c.tf().widgets.size(), 2u);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 3 - Tf2dCanvas::kDefaultSize / 2);  // centre stays at (3, 10)
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].y, 10 - Tf2dCanvas::kDefaultSize / 2);
}

TEST(Tf2dCanvas, DraggingTheInteriorMovesAndClampsToTheCanvas) {
  Tf2dCanvas c;
  click(c, {100, 100});  // box 84..116
  drag(c, {100, 100}, {130, 90});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 114);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y, 74);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, 32);
  drag(c, {130, 90}, {400, -300});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 256 - 32);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y, 0);
  EXPECT_FALSE(c.takeColourRequest());
}

TEST(Tf2dCanvas, AGaussMovesOverTheBorderUntilItsCentre) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Gauss, 100, 100, 40, 20, kGrey));
  drag(c, {120, 110}, {-500, 900});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, -20);   // centre x 0
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y, 246);   // centre y 256
}

TEST(Tf2dCanvas, AGaussEdgeMayLeaveTheCanvasWhileItsCentreStaysOn) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Gauss, 100, 100, 40, 20, kGrey));
  drag(c, {100, 110}, {-500, 110});  // the left edge
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, -140);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x + c.tf().widgets[0].w, 140);  // centre x = 0
  Tf2dCanvas s;
  s.addWidget(Widget::make(WidgetKind::Solid, 100, 100, 40, 20, kGrey));
  drag(s, {100, 110}, {-500, 110});
  EXPECT_DOUBLE_EQ(s.tf().widgets[0].x, 0) << "a solid stops at the border";
}

TEST(Tf2dCanvas, MovementWithinTheClickSlopIsAClickNotADrag) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 84, 84, 32, 32, kGrey));
  const auto v = c.version();
  c.mouseDown({100, 100}, MouseButton::Left, false);
  c.mouseMove({100.5, 100.5}, false);
  EXPECT_EQ(c.dragKind(), DragKind::Pending);
  c.mouseUp({100.5, 100.5});
  EXPECT_EQ(c.version(), v);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 84);
  const auto request = c.takeColourRequest();
  ASSERT_TRUE(request);
  EXPECT_EQ(request->widget, 0);
  EXPECT_EQ(request->vertexMask, 0xFu);
  EXPECT_EQ(request->rgba, kGrey);
  EXPECT_FALSE(c.takeColourRequest()) << "a request is taken once";
}

TEST(Tf2dCanvas, DraggingAVertexResizesBothItsEdges) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 84, 84, 32, 32, kGrey));
  EXPECT_EQ(c.hitTest({116, 116}), (Hit{0, HitPart::Vertex, 2}));
  drag(c, {116, 116}, {126, 130});
  const Widget& w = c.tf().widgets[0];
  EXPECT_DOUBLE_EQ(w.x, 84);
  EXPECT_DOUBLE_EQ(w.y, 84);
  EXPECT_DOUBLE_EQ(w.w, 42);
  EXPECT_DOUBLE_EQ(w.h, 46);
  // The upper-left vertex moves x and y, keeping the lower-right corner.
  drag(c, {84, 84}, {80, 90});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 80);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y, 90);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x + c.tf().widgets[0].w, 126);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].y + c.tf().widgets[0].h, 130);
}

TEST(Tf2dCanvas, DraggingAnEdgeResizesOnlyThatEdgeDownToTheMinimumSize) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 84, 84, 32, 32, kGrey));
  EXPECT_EQ(c.hitTest({116, 100}), (Hit{0, HitPart::Edge, 1}));
  drag(c, {116, 100}, {140, 120});  // right edge: the y movement is ignored
  Widget w = c.tf().widgets[0];
  EXPECT_DOUBLE_EQ(w.x, 84);
  EXPECT_DOUBLE_EQ(w.w, 56);
  EXPECT_DOUBLE_EQ(w.y, 84);
  EXPECT_DOUBLE_EQ(w.h, 32);
  drag(c, {100, 84}, {100, 60});  // top edge
  w = c.tf().widgets[0];
  EXPECT_DOUBLE_EQ(w.y, 60);
  EXPECT_DOUBLE_EQ(w.h, 56);
  drag(c, {140, 90}, {10, 90});  // right edge past the left one
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, Tf2dCanvas::kMinSize);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 84);
  // An edge stops at the canvas border.
  drag(c, {84, 90}, {-40, 90}, true);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 0);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x + c.tf().widgets[0].w, 85);
}

TEST(Tf2dCanvas, TheSharedEdgeOfTwoSnappedWidgetsResizesBoth) {
  Tf2dCanvas c = twoSolids(50, 50, 100, 50);  // A 50..100, B 100..150, both y 50..100
  EXPECT_EQ(c.hitTest({100, 75}), (Hit{1, HitPart::Edge, 3})) << "the topmost widget's edge";
  drag(c, {100, 75}, {120, 75});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 50);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, 70);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 120);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].w, 30);
  // Back to the left, to the minimum size of the left one.
  drag(c, {120, 75}, {0, 75});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, Tf2dCanvas::kMinSize);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 51);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x + c.tf().widgets[1].w, 150);
}

TEST(Tf2dCanvas, ShiftResizesOnlyTheGrabbedWidget) {
  Tf2dCanvas c = twoSolids(50, 50, 100, 50);
  drag(c, {100, 75}, {120, 75}, /*shift=*/true);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, 50) << "A keeps its right edge";
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 120);
}

TEST(Tf2dCanvas, EdgesOnOneLineWithoutOverlapAreNotShared) {
  Tf2dCanvas c = twoSolids(50, 50, 100, 50, /*by=*/150);  // B below A: edges on x = 100 do not overlap
  drag(c, {100, 175}, {120, 175});
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, 50);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 120);
}

TEST(Tf2dCanvas, MovingSnapsToANeighbourUnlessShiftIsHeld) {
  for (bool shift : {false, true}) {
    Tf2dCanvas c = twoSolids(50, 50, 110, 50);
    drag(c, {135, 75}, {128, 76}, shift);  // B's left edge to 103, its top to 51
    const Widget& b = c.tf().widgets[1];
    if (shift) {
      EXPECT_DOUBLE_EQ(b.x, 103);
      EXPECT_DOUBLE_EQ(b.y, 51);
    } else {
      EXPECT_DOUBLE_EQ(b.x, 100) << "snapped to A's right edge";
      EXPECT_DOUBLE_EQ(b.y, 50) << "snapped to A's top edge";
    }
  }
}

TEST(Tf2dCanvas, APlacedWidgetSnapsAndShiftDuringTheMoveAloneTurnsSnappingOff) {
  for (bool shift : {false, true}) {
    Tf2dCanvas c;
    c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));
    click(c, {119, 75}, MouseButton::Left, shift);  // box 103..135
    ASSERT_EQ(c.tf().widgets.size(), 2u);
    EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, shift ? 103 : 100);
    EXPECT_DOUBLE_EQ(c.tf().widgets[1].y, 59) << "too far from any horizontal line";
  }
  Tf2dCanvas c = twoSolids(50, 50, 110, 50);
  c.mouseDown({135, 75}, MouseButton::Left, false);
  c.mouseMove({128, 76}, true);  // Shift pressed after the press
  c.mouseUp({128, 76});
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 103);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].y, 51);
}

TEST(Tf2dCanvas, AResizedEdgeSnapsToANeighboursSnapLineUnlessShiftIsHeld) {
  for (bool shift : {false, true}) {
    Tf2dCanvas c = twoSolids(50, 50, 150, 50);
    drag(c, {150, 75}, {102, 75}, shift);  // B's left edge
    EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, shift ? 102 : 100);
    EXPECT_DOUBLE_EQ(c.tf().widgets[1].x + c.tf().widgets[1].w, 200);
    EXPECT_DOUBLE_EQ(c.tf().widgets[0].w, 50) << "A was not a shared-edge partner";
  }
}

TEST(Tf2dCanvas, APeakSnapsByItsMiddleAndAGaussNeverSnaps) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));   // right edge x = 100
  c.addWidget(Widget::make(WidgetKind::Peak, 60, 100, 40, 20, kGrey));  // middle 80, just below
  // The peak's right edge from 100 to 142: its middle would be 101, within reach of x = 100.
  ASSERT_EQ(c.hitTest({100, 110}), (Hit{1, HitPart::Edge, 1}));
  drag(c, {100, 110}, {142, 110});
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 60);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x + 0.5 * c.tf().widgets[1].w, 100);
  Tf2dCanvas g;
  g.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));
  g.addWidget(Widget::make(WidgetKind::Gauss, 110, 50, 50, 50, kGrey));
  drag(g, {135, 75}, {128, 75});
  EXPECT_DOUBLE_EQ(g.tf().widgets[1].x, 103);
}

TEST(Tf2dCanvas, HitTestPrefersTheTopmostWidgetAndHandlesOverInteriors) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 100, 100, kGrey));
  c.addWidget(Widget::make(WidgetKind::Solid, 80, 80, 40, 40, kGrey));
  EXPECT_EQ(c.hitTest({100, 100}), (Hit{1, HitPart::Interior, -1}));
  EXPECT_EQ(c.hitTest({60, 60}), (Hit{0, HitPart::Interior, -1}));
  EXPECT_EQ(c.hitTest({51, 149}), (Hit{0, HitPart::Vertex, 3}));
  EXPECT_EQ(c.hitTest({10, 10}), Hit{});
  // A handle of the lower widget under the upper one's interior still wins.
  c.addWidget(Widget::make(WidgetKind::Solid, 40, 40, 30, 30, kGrey));
  EXPECT_EQ(c.hitTest({50.5, 50.5}), (Hit{0, HitPart::Vertex, 0}));
}

TEST(Tf2dCanvas, ZOrderFollowsTheSelection) {
  Tf2dCanvas c;
  for (int i = 0; i < 3; ++i) c.addWidget(Widget::make(WidgetKind::Solid, 10.0 + 50 * i, 10, 20, 20, kGrey));
  c.select(0);
  EXPECT_TRUE(c.key(Key::PageUp, kNoMods).handled);
  EXPECT_DOUBLE_EQ(c.tf().widgets[2].x, 10);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 60);
  EXPECT_EQ(c.selected(), 2);
  c.sendToBack(2);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 10);
  EXPECT_DOUBLE_EQ(c.tf().widgets[1].x, 60);
  EXPECT_EQ(c.selected(), 0);
  c.select(2);
  EXPECT_EQ(c.key(Key::PageDown, kNoMods).action, Action::SendToBack);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 110);
  EXPECT_EQ(c.selected(), 0);
  // The order is the compositing order: the top widget wins where two overlap.
  Tf2dCanvas o;
  o.addWidget(Widget::make(WidgetKind::Solid, 0, 0, 100, 100, {1, 0, 0, 1}));
  o.addWidget(Widget::make(WidgetKind::Solid, 0, 0, 100, 100, {0, 0, 1, 1}));
  EXPECT_EQ(o.tf().evaluate(50, 50)[2], 1.0);
  o.bringToFront(0);
  EXPECT_EQ(o.tf().evaluate(50, 50)[0], 1.0);
}

TEST(Tf2dCanvas, RightClickDeletesTheWidgetUnderTheCursor) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));
  c.addWidget(Widget::make(WidgetKind::Peak, 150, 50, 50, 50, kGrey));
  c.select(1);
  click(c, {10, 10}, MouseButton::Right);
  EXPECT_EQ(c.tf().widgets.size(), 2u) << "empty canvas: nothing";
  click(c, {75, 75}, MouseButton::Right);
  ASSERT_EQ(c.tf().widgets.size(), 1u);
  EXPECT_EQ(c.tf().widgets[0].kind, WidgetKind::Peak);
  EXPECT_EQ(c.selected(), 0) << "the selection follows its widget";
  EXPECT_EQ(c.key(Key::Delete, kNoMods).action, Action::DeleteSelected);
  EXPECT_TRUE(c.tf().widgets.empty());
  EXPECT_EQ(c.selected(), -1);
}

TEST(Tf2dCanvas, TheWheelSetsTheAlphaOfTheLastUsedWidget) {
  Tf2dCanvas c;
  EXPECT_FALSE(c.wheel(1)) << "nothing selected";
  c.setTool(WidgetKind::Free);
  click(c, {50, 50});
  click(c, {150, 150});  // the last used
  EXPECT_TRUE(c.wheel(-4));
  for (const auto& rgba : c.tf().widgets[1].rgba) EXPECT_NEAR(rgba[3], 1 - 4 * Tf2dCanvas::kWheelAlphaStep, 1e-12);
  EXPECT_EQ(c.tf().widgets[0].rgba[0][3], 1.0) << "the other widget is untouched";
  c.wheel(-100);
  EXPECT_EQ(c.tf().widgets[1].rgba[2][3], 0.0);
  // Clicking the first makes it the last used.
  click(c, {50, 50});
  c.wheel(-2);
  EXPECT_NEAR(c.tf().widgets[0].rgba[0][3], 0.9, 1e-12);
  c.wheel(100);
  EXPECT_EQ(c.tf().widgets[0].rgba[0][3], 1.0);
}

TEST(Tf2dCanvas, AFreeWidgetsVertexAndEdgeClicksColourOnlyThoseVertices) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Free, 50, 50, 100, 100, kGrey));
  click(c, {150, 50});  // upper-right vertex
  auto r = c.takeColourRequest();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->vertexMask, 1u << 1);
  EXPECT_TRUE(c.setColour({1, 0, 0, 1}));
  EXPECT_EQ(c.tf().widgets[0].rgba[1], (std::array<double, 4>{1, 0, 0, 1}));
  EXPECT_EQ(c.tf().widgets[0].rgba[0], kGrey);
  click(c, {100, 150});  // bottom edge: vertices 2 and 3
  r = c.takeColourRequest();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->vertexMask, (1u << 2) | (1u << 3));
  c.setColour({0, 1, 0, 1});
  EXPECT_EQ(c.tf().widgets[0].rgba[2], (std::array<double, 4>{0, 1, 0, 1}));
  EXPECT_EQ(c.tf().widgets[0].rgba[3], (std::array<double, 4>{0, 1, 0, 1}));
  EXPECT_EQ(c.tf().widgets[0].rgba[1], (std::array<double, 4>{1, 0, 0, 1}));
  click(c, {100, 100});  // the body: all four
  EXPECT_EQ(c.takeColourRequest()->vertexMask, 0xFu);
  c.setColour({0, 0, 1, 2});  // clamped
  for (const auto& rgba : c.tf().widgets[0].rgba) EXPECT_EQ(rgba, (std::array<double, 4>{0, 0, 1, 1}));
  // A solid widget always takes one colour.
  c.addWidget(Widget::make(WidgetKind::Solid, 200, 200, 20, 20, kGrey));
  c.setColour(1, 1u << 2, {1, 1, 0, 1});
  for (const auto& rgba : c.tf().widgets[1].rgba) EXPECT_EQ(rgba, (std::array<double, 4>{1, 1, 0, 1}));
}

TEST(Tf2dCanvas, VersionCountsTransferFunctionChangesOnly) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));
  const auto v = c.version();
  c.view().zoomAbout({75, 75}, 2);
  c.setTool(WidgetKind::Gauss);
  c.select(-1);
  c.key(Key::H, kCtrl);
  EXPECT_EQ(c.version(), v);
  c.nudge(1, 0);
  EXPECT_EQ(c.version(), v) << "nothing selected";
  c.select(0);
  c.key(Key::Right, kNoMods);
  EXPECT_GT(c.version(), v);
  EXPECT_DOUBLE_EQ(c.tf().widgets[0].x, 50 + Tf2dCanvas::kNudge * c.view().scale());
}

TEST(Tf2dCanvas, TheZoomViewMapsPanelFractionsToCanvasUnits) {
  CanvasView v;
  EXPECT_DOUBLE_EQ(v.toCanvas(0.5, 0.25).x, 128);
  EXPECT_DOUBLE_EQ(v.toCanvas(0.5, 0.25).y, 64);
  v.zoomAbout({64, 64}, 2);
  EXPECT_DOUBLE_EQ(v.size, 128);
  EXPECT_DOUBLE_EQ(v.scale(), 0.5);
  EXPECT_DOUBLE_EQ(v.x0, 32);  // (64, 64) stays at the fraction 0.25
  EXPECT_DOUBLE_EQ(v.toFraction({64, 64})[0], 0.25);
  EXPECT_DOUBLE_EQ(v.toCanvas(1, 1).x, 160);
  const auto tex = v.textureRect();
  EXPECT_DOUBLE_EQ(tex[0], 0.125);
  EXPECT_DOUBLE_EQ(tex[2], 0.625);
  v.pan(-100, 500);
  EXPECT_DOUBLE_EQ(v.x0, 0);
  EXPECT_DOUBLE_EQ(v.y0, 128);
  v.zoomAbout({10, 200}, 1000);
  EXPECT_DOUBLE_EQ(v.size, CanvasView::kMinViewSize);
  v.zoomAbout({10, 200}, 1e-6);
  EXPECT_DOUBLE_EQ(v.size, 256);
  EXPECT_DOUBLE_EQ(v.x0, 0);
  EXPECT_DOUBLE_EQ(v.y0, 0);
}

TEST(Tf2dCanvas, ToleranceAndNewWidgetSizeScaleWithTheZoom) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 100, 100, 20, 20, kGrey));
  EXPECT_EQ(c.hitTest({98, 110}).part, HitPart::Edge);
  c.zoomWheel({110, 110}, std::log(4.0) / std::log(Tf2dCanvas::kZoomStep));  // 4x
  EXPECT_NEAR(c.view().zoom(), 4, 1e-9);
  EXPECT_EQ(c.hitTest({98, 110}).part, HitPart::None) << "2 units is 8 on-screen units at 4x";
  EXPECT_EQ(c.hitTest({99.5, 110}).part, HitPart::Edge);
  click(c, {90, 90});
  EXPECT_NEAR(c.tf().widgets[1].w, Tf2dCanvas::kDefaultSize / 4, 1e-9);
  c.key(Key::Num0, kCtrl);
  EXPECT_DOUBLE_EQ(c.view().size, 256);
  c.key(Key::Plus, kCtrl);
  EXPECT_NEAR(c.view().zoom(), Tf2dCanvas::kZoomStep, 1e-12);
  c.key(Key::Minus, kCtrl);
  EXPECT_NEAR(c.view().zoom(), 1, 1e-12);
}

TEST(Tf2dCanvas, MiddleDragPansTheZoomedView) {
  Tf2dCanvas c;
  c.view().zoomAbout({128, 128}, 2);  // x0 = y0 = 64
  // The app maps a pixel to canvas units through the current view each time.
  const auto at = [&](double u, double v) { return c.view().toCanvas(u, v); };
  c.mouseDown(at(0.5, 0.5), MouseButton::Middle, false);
  c.mouseMove(at(0.25, 0.5), false);  // a quarter of the panel to the left: the view moves right 32
  c.mouseMove(at(0.25, 0.5), false);  // no drift when the mouse stays put
  c.mouseUp(at(0.25, 0.5));
  EXPECT_DOUBLE_EQ(c.view().x0, 96);
  EXPECT_DOUBLE_EQ(c.view().y0, 64);
  EXPECT_TRUE(c.tf().widgets.empty()) << "a middle click places nothing";
}

TEST(Tf2dCanvas, EscapeCancelsADragAndAPlacement) {
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 50, 50, 50, kGrey));
  const auto before = c.tf();
  c.mouseDown({75, 75}, MouseButton::Left, false);
  c.mouseMove({150, 150}, false);
  EXPECT_FALSE(c.tf() == before);
  EXPECT_EQ(c.key(Key::Escape, kNoMods).action, Action::CancelDrag);
  EXPECT_TRUE(c.tf() == before);
  EXPECT_EQ(c.dragKind(), DragKind::None);
  c.mouseDown({200, 200}, MouseButton::Left, false);
  EXPECT_EQ(c.tf().widgets.size(), 2u);
  c.cancelDrag();
  EXPECT_TRUE(c.tf() == before);
  EXPECT_EQ(c.selected(), -1);
}

TEST(Tf2dCanvas, CanvasHotkeysSetToolsClearAndHelpLinesAndPassTheRestOn) {
  Tf2dCanvas c;
  const std::pair<Key, WidgetKind> tools[] = {{Key::Num2, WidgetKind::Peak}, {Key::Num3, WidgetKind::Gauss},
                                              {Key::Num4, WidgetKind::Free}, {Key::Num1, WidgetKind::Solid}};
  for (const auto& [key, kind] : tools) {
    EXPECT_TRUE(c.key(key, kCtrl).handled);
    EXPECT_EQ(c.tool(), kind);
  }
  EXPECT_FALSE(c.helpLinesShown());
  c.key(Key::H, kCtrl);
  EXPECT_TRUE(c.helpLinesShown());
  c.addWidget(Widget::make(WidgetKind::Solid, 50, 60, 10, 20, kGrey));
  c.addWidget(Widget::make(WidgetKind::Solid, 60, 60, 10, 20, kGrey));
  const std::vector<HelpLine> lines = c.helpLines();
  const std::vector<HelpLine> want = {{true, 50}, {true, 60}, {true, 70}, {false, 60}, {false, 80}};
  EXPECT_EQ(lines, want);
  const KeyResult clear = c.key(Key::E, kAlt);
  EXPECT_EQ(clear.action, Action::ClearTf2d);
  EXPECT_TRUE(clear.handled);
  EXPECT_TRUE(c.tf().widgets.empty());
  for (const auto& [key, action] : std::vector<std::pair<Key, Action>>{{Key::L, Action::LoadTf2d},
                                                                      {Key::S, Action::SaveTf2d},
                                                                      {Key::C, Action::ConvertTf1d},
                                                                      {Key::Num2, Action::ModeLhValues},
                                                                      {Key::O, Action::ColouriseHistogram}}) {
    const KeyResult r = c.key(key, kAlt);
    EXPECT_EQ(r.action, action);
    EXPECT_FALSE(r.handled) << actionName(action) << " is the app's";
  }
  EXPECT_EQ(c.key(Key::X, kNoMods).action, Action::None);
}

TEST(Tf2dCanvas, LoadSaveAndConvertGoThroughTheIoFormats) {
  test::TempDir dir;
  Tf2dCanvas c;
  c.addWidget(Widget::make(WidgetKind::Peak, 10, 20, 30, 40, {1, 0.5, 0, 0.25}));
  c.save(dir.file("a.tf2d"));
  Tf2dCanvas d;
  d.load(dir.file("a.tf2d"), 0, 1);
  EXPECT_TRUE(d.tf() == c.tf());
  EXPECT_EQ(d.selected(), -1);
  // A broken file changes nothing.
  test::writeText(dir.file("bad.tf2d"), "transfer function definition.2D :\nnode: type: 2 9 color: 1 2 3 4\n");
  const auto v = d.version();
  EXPECT_THROW(d.load(dir.file("bad.tf2d"), 0, 1), io::InputError);
  EXPECT_TRUE(d.tf() == c.tf());
  EXPECT_EQ(d.version(), v);
  // Convert 1D TF: the LUT rows are the 1D function.
  io::TransferFunction1D tf1 = io::transferFunctionPreset("part");
  d.convertTf1d(tf1, 0, 1);
  const auto lut = d.tf().lookupTable();
  const auto want = tf1.evaluate(100.5 / 256, 0, 1);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(lut[200 * 256 + 100][k], want[k], 1e-5);
  EXPECT_GT(d.version(), v);
}

}  // namespace
}  // namespace ctvdb::panel
