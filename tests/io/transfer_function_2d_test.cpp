// The 2D transfer function: Listing 3.1, the .tf2d format, widget evaluation, compositing,
// snapping and the exact "Convert 1D TF".
#include "io/transfer_function_2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;
using io::TransferFunction2D;
using io::Widget;
using io::WidgetKind;

namespace {

// Listing 3.1 of the thesis, verbatim (without the listing's line numbers).
const char* kListing31 =
    "transfer function definition.2D :\n"
    "\n"
    "node: type: 2 1 color: 255 255 255 255\n"
    "    position: 72.843307 20.256882 145.504272 143.889908\n"
    "node: type: 2 3 color: 170 0 0 25 0 170 0 0 200 0 200 0 75 0 50 150\n"
    "    position: 1.094017 83.963310 80.592590 142.972488\n"
    "node: type: 2 1 color: 255 170 127 25\n"
    "    position: 0.000000 44.036705 78.404556 71.045876\n"
    "\n"
    "end TFD\n";

std::string parseError(const std::string& text) {
  try {
    io::parseTransferFunction2D(text, "test.tf2d");
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "test.tf2d");
    return e.problem();
  }
  return "";
}

void expectRgba(const std::array<double, 4>& got, const std::array<double, 4>& want, double tol = 1e-12) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], want[k], tol) << "component " << k;
}

}  // namespace

TEST(Tf2dFile, Listing31LoadsVerbatim) {
  const TransferFunction2D tf = io::parseTransferFunction2D(kListing31, "listing.tf2d");
  ASSERT_EQ(tf.widgets.size(), 3u);
  const Widget& a = tf.widgets[0];
  EXPECT_EQ(a.kind, WidgetKind::Peak);
  EXPECT_EQ(a.x, 72.843307);
  EXPECT_EQ(a.y, 20.256882);
  EXPECT_EQ(a.w, 145.504272);
  EXPECT_EQ(a.h, 143.889908);
  for (int v = 0; v < 4; ++v) expectRgba(a.rgba[v], {1, 1, 1, 1}, 0);
  const Widget& b = tf.widgets[1];
  EXPECT_EQ(b.kind, WidgetKind::Free);
  EXPECT_EQ(b.x, 1.094017);
  EXPECT_EQ(b.y, 83.963310);
  EXPECT_EQ(b.w, 80.592590);
  EXPECT_EQ(b.h, 142.972488);
  expectRgba(b.rgba[0], {170 / 255.0, 0, 0, 25 / 255.0}, 0);       // upper left
  expectRgba(b.rgba[1], {0, 170 / 255.0, 0, 0}, 0);                 // upper right
  expectRgba(b.rgba[2], {200 / 255.0, 0, 200 / 255.0, 0}, 0);       // lower right
  expectRgba(b.rgba[3], {75 / 255.0, 0, 50 / 255.0, 150 / 255.0}, 0);  // lower left
  const Widget& c = tf.widgets[2];
  EXPECT_EQ(c.kind, WidgetKind::Peak);
  EXPECT_EQ(c.x, 0.0);
  EXPECT_EQ(c.y, 44.036705);
  EXPECT_EQ(c.w, 78.404556);
  EXPECT_EQ(c.h, 71.045876);
  expectRgba(c.rgba[0], {1, 170 / 255.0, 127 / 255.0, 25 / 255.0}, 0);
}

TEST(Tf2dFile, Listing31RoundTripsByteForByte) {
  const TransferFunction2D tf = io::parseTransferFunction2D(kListing31, "listing.tf2d");
  EXPECT_EQ(io::formatTransferFunction2D(tf), kListing31);
}

TEST(Tf2dFile, RoundTripOfArbitraryValuesIsExact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TransferFunction2D tf;
  for (int i = 0; i < 12; ++i) {
    Widget w = Widget::make(static_cast<WidgetKind>(i % 4), 256 * u(rng) - 20, 256 * u(rng), 1 + 100 * u(rng),
                            1e-3 + 80 * u(rng), {0, 0, 0, 0});
    for (auto& v : w.rgba)
      for (auto& c : v) c = i % 2 ? std::round(255 * u(rng)) / 255.0 : u(rng);
    if (w.kind != WidgetKind::Free) w.rgba[1] = w.rgba[2] = w.rgba[3] = w.rgba[0];
    tf.widgets.push_back(w);
  }
  const std::string text = io::formatTransferFunction2D(tf);
  const TransferFunction2D back = io::parseTransferFunction2D(text, "rt.tf2d");
  ASSERT_EQ(back.widgets.size(), tf.widgets.size());
  for (std::size_t i = 0; i < tf.widgets.size(); ++i) {
    SCOPED_TRACE(i);
    const Widget &a = tf.widgets[i], &b = back.widgets[i];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.w, b.w);
    EXPECT_EQ(a.h, b.h);
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 4; ++k) {
        if (i % 2) EXPECT_EQ(a.rgba[v][k], b.rgba[v][k]);  // 1/255 multiples: exact
        else EXPECT_NEAR(a.rgba[v][k], b.rgba[v][k], 1e-15);
      }
  }
  EXPECT_EQ(io::formatTransferFunction2D(back), text);
}

TEST(Tf2dFile, WriteReadFileAndFreeWithOneColour) {
  test::TempDir dir;
  const TransferFunction2D tf = io::parseTransferFunction2D(kListing31, "listing.tf2d");
  io::writeTransferFunction2D(dir.file("a.tf2d"), tf);
  EXPECT_EQ(io::readTransferFunction2D(dir.file("a.tf2d")), tf);
  // A free node with one colour: all four vertices get it. Tokens may also share a line.
  const TransferFunction2D one = io::parseTransferFunction2D(
      "transfer function definition.2D :\nnode: type: 2 3 color: 0 51 102 255 position: 1 2 3 4\nend TFD", "x");
  ASSERT_EQ(one.widgets.size(), 1u);
  for (int v = 0; v < 4; ++v) expectRgba(one.widgets[0].rgba[v], {0, 0.2, 0.4, 1}, 0);
  // No nodes at all is an empty, transparent function.
  EXPECT_TRUE(io::parseTransferFunction2D("transfer function definition.2D :\n\nend TFD\n", "x").widgets.empty());
}

TEST(Tf2dFile, ErrorsNameTheLine) {
  const std::string h = "transfer function definition.2D :\n";
  EXPECT_EQ(parseError(""), "line 1: expected the header 'transfer function definition.2D :'");
  EXPECT_EQ(parseError("\n\ntransfer function 2D :\n"), "line 3: expected the header 'transfer function definition.2D :'");
  EXPECT_EQ(parseError(h), "line 1: missing 'end TFD'");
  EXPECT_EQ(parseError(h + "\nnode: type: 2 1 color: 1 2 3 4\n  position: 0 0 1 1\n"), "line 4: missing 'end TFD'");
  EXPECT_EQ(parseError(h + "\nnode: type: 3 1 color: 1 2 3 4\n  position: 0 0 1 1\nend TFD\n"),
            "line 3: unsupported node type '3 1' (the first number must be 2)");
  EXPECT_EQ(parseError(h + "node: type: 2 4 color: 1 2 3 4\n  position: 0 0 1 1\nend TFD\n"),
            "line 2: unknown widget kind 4 (0 solid, 1 peak, 2 gauss, 3 free)");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 3\n  position: 0 0 1 1\nend TFD\n"),
            "line 2: expected 4 colour components for this node, got 3");
  EXPECT_EQ(parseError(h + "node: type: 2 3 color: 1 2 3 4 5 6 7 8\n  position: 0 0 1 1\nend TFD\n"),
            "line 2: expected 4 or 16 colour components for this node, got 8");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 300 4\n  position: 0 0 1 1\nend TFD\n"),
            "line 2: colour component 300 is outside 0..255");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 3 4\n  position: 0 abc 1 1\nend TFD\n"),
            "line 3: bad number for Y: 'abc'");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 3 4\n  position: 0 0 1\nend TFD\n"),
            "line 4: bad number for H: 'end'");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 3 4\n  position: 0 0 0 1\nend TFD\n"),
            "line 3: the node's size 0 x 1 is not positive");
  EXPECT_EQ(parseError(h + "node: type: 2 1 color: 1 2 3 4\n  position: nan 0 1 1\nend TFD\n"),
            "line 3: X is not finite: 'nan'");
  EXPECT_EQ(parseError(h + "node: type: 2 1 colour: 1 2 3 4\n"), "line 2: expected 'color:', got 'colour:'");
  EXPECT_EQ(parseError(h + "\nnode: type: 2 1 color: 1 2 3 4\n"), "line 3: expected 'position:', got the end of the file");
  EXPECT_EQ(parseError(h + "widget:\n"), "line 2: expected 'node:' or 'end TFD', got 'widget:'");
  EXPECT_EQ(parseError(h + "end TFD\nnode:\n"), "line 3: unexpected 'node:' after 'end TFD'");
  EXPECT_EQ(parseError(h + "end\n"), "line 2: expected 'end TFD', got the end of the file");
  try {
    io::parseTransferFunction2D("nope", "my.tf2d");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "my.tf2d: line 1: expected the header 'transfer function definition.2D :'");
  }
  EXPECT_THROW(io::readTransferFunction2D("/nonexistent/x.tf2d"), io::InputError);
}

TEST(TransferFunction2D, SolidAndPeakEvaluation) {
  const Widget s = Widget::make(WidgetKind::Solid, 10, 20, 40, 30, {0.2, 0.4, 0.6, 0.8});
  expectRgba(s.evaluate(10, 20), {0.2, 0.4, 0.6, 0.8});
  expectRgba(s.evaluate(49.9, 49.9), {0.2, 0.4, 0.6, 0.8});
  expectRgba(s.evaluate(50, 30), {0, 0, 0, 0});  // half-open box
  expectRgba(s.evaluate(9.99, 30), {0, 0, 0, 0});
  const Widget p = Widget::make(WidgetKind::Peak, 10, 20, 40, 30, {0.2, 0.4, 0.6, 0.8});
  expectRgba(p.evaluate(30, 25), {0.2, 0.4, 0.6, 0.8});   // the middle: full alpha
  expectRgba(p.evaluate(30, 45), {0.2, 0.4, 0.6, 0.8});   // constant along y
  expectRgba(p.evaluate(10, 25), {0.2, 0.4, 0.6, 0.0});   // the left edge
  expectRgba(p.evaluate(20, 25), {0.2, 0.4, 0.6, 0.4});   // a quarter in: half alpha
  expectRgba(p.evaluate(45, 25), {0.2, 0.4, 0.6, 0.2});   // 5 from the right edge
}

TEST(TransferFunction2D, GaussEvaluation) {
  const Widget g = Widget::make(WidgetKind::Gauss, 0, 0, 40, 20, {1, 0.5, 0, 0.6});
  expectRgba(g.evaluate(20, 10), {1, 0.5, 0, 0.6});
  EXPECT_NEAR(g.evaluate(0, 10)[3], 0.6 * std::exp(-io::kGaussK), 1e-12);   // left edge middle
  EXPECT_NEAR(g.evaluate(20, 0)[3], 0.6 * std::exp(-io::kGaussK), 1e-12);   // top edge middle
  EXPECT_NEAR(g.evaluate(30, 15)[3], 0.6 * std::exp(-io::kGaussK * 0.5), 1e-12);
  EXPECT_NEAR(g.evaluate(0, 0)[3], 0.6 * std::exp(-2 * io::kGaussK), 1e-12);
  EXPECT_EQ(g.evaluate(41, 10)[3], 0.0);
}

TEST(TransferFunction2D, FreeIsBilinearInTheDocumentedVertexOrder) {
  Widget f = Widget::make(WidgetKind::Free, 0, 0, 10, 10, {0, 0, 0, 0});
  f.rgba[0] = {1, 0, 0, 0.1};  // upper left
  f.rgba[1] = {0, 1, 0, 0.2};  // upper right
  f.rgba[2] = {0, 0, 1, 0.3};  // lower right
  f.rgba[3] = {1, 1, 1, 0.4};  // lower left
  expectRgba(f.evaluate(0, 0), f.rgba[0]);
  expectRgba(f.evaluate(5, 0), {0.5, 0.5, 0, 0.15});
  expectRgba(f.evaluate(0, 5), {1, 0.5, 0.5, 0.25});
  expectRgba(f.evaluate(5, 5), {0.5, 0.5, 0.5, 0.25});
  expectRgba(f.evaluate(9.999999, 9.999999), f.rgba[2], 1e-6);
  expectRgba(f.evaluate(0, 9.999999), f.rgba[3], 1e-6);
}

TEST(TransferFunction2D, LaterWidgetsAreOnTopBackToFront) {
  TransferFunction2D tf;
  tf.widgets.push_back(Widget::make(WidgetKind::Solid, 0, 0, 256, 256, {1, 0, 0, 0.5}));   // bottom (back)
  tf.widgets.push_back(Widget::make(WidgetKind::Solid, 0, 0, 128, 256, {0, 0, 1, 0.25}));  // on top
  // Left half: blue over red. Premultiplied: c = (0,0,0.25,0.25) + 0.75 (0.5,0,0,0.5).
  const double a = 0.25 + 0.75 * 0.5;
  expectRgba(tf.evaluate(10.5, 100.5), {0.375 / a, 0, 0.25 / a, a});
  // The other order gives a different colour: red over blue.
  TransferFunction2D rev;
  rev.widgets = {tf.widgets[1], tf.widgets[0]};
  const double a2 = 0.5 + 0.5 * 0.25;
  expectRgba(rev.evaluate(10.5, 100.5), {0.5 / a2, 0, 0.125 / a2, a2});
  // An opaque widget on top hides what lies below.
  tf.widgets.push_back(Widget::make(WidgetKind::Solid, 0, 0, 64, 64, {0, 1, 0, 1}));
  expectRgba(tf.evaluate(10.5, 10.5), {0, 1, 0, 1});
  // The LUT: row = gradient bin from the bottom of the canvas, column = density bin.
  const auto lut = tf.lookupTable();
  ASSERT_EQ(lut.size(), 256u * 256u);
  auto at = [&](int d, int g) { return lut[static_cast<std::size_t>(g) * 256 + d]; };
  EXPECT_FLOAT_EQ(at(10, 255)[1], 1.0f);  // canvas y = 0.5: the top row is the last gradient bin
  EXPECT_FLOAT_EQ(at(10, 0)[3], static_cast<float>(a));
  EXPECT_FLOAT_EQ(at(200, 0)[0], 1.0f);
  EXPECT_FLOAT_EQ(at(200, 0)[3], 0.5f);
  EXPECT_FLOAT_EQ(at(63, 192)[1], 1.0f);  // canvas y = 63.5 < 64
  EXPECT_FLOAT_EQ(at(63, 191)[1], 0.0f);  // canvas y = 64.5: below the green box
  // Transparent everywhere outside any widget; a transparent widget keeps its colour.
  TransferFunction2D clear;
  clear.widgets.push_back(Widget::make(WidgetKind::Solid, 0, 0, 10, 10, {0.3, 0.6, 0.9, 0}));
  expectRgba(clear.evaluate(5, 5), {0.3, 0.6, 0.9, 0});
  expectRgba(clear.evaluate(50, 50), {0, 0, 0, 0});
}

TEST(TransferFunction2D, SnappingFollowsA4) {
  TransferFunction2D tf;
  tf.widgets.push_back(Widget::make(WidgetKind::Solid, 100, 100, 50, 50, {1, 1, 1, 1}));  // 0
  tf.widgets.push_back(Widget::make(WidgetKind::Solid, 152, 97, 30, 40, {1, 1, 1, 1}));   // 1: right of 0
  // Solid: its left edge (152) snaps to 0's right edge (150), its top (97) to 0's top (100).
  TransferFunction2D s = io::snapWidget(tf, 1, 4.0);
  EXPECT_EQ(s.widgets[1].x, 150.0);
  EXPECT_EQ(s.widgets[1].y, 100.0);
  EXPECT_EQ(s.widgets[1].w, 30.0);  // moved, not resized
  EXPECT_EQ(s.widgets[0], tf.widgets[0]);
  // Beyond the tolerance: no snap.
  EXPECT_EQ(io::snapWidget(tf, 1, 1.5).widgets[1], tf.widgets[1]);
  // Far away in y (the boxes don't touch): no snap in x either.
  TransferFunction2D far = tf;
  far.widgets[1].y = 200;
  EXPECT_EQ(io::snapWidget(far, 1, 4.0).widgets[1], far.widgets[1]);
  // (The nearest candidate wins above: top 97 -> 100 is 3 away, bottom 137 -> 150 is 13.)
  // Peak: snaps top/bottom, and vertically its middle (not its edges) to others' lines.
  TransferFunction2D p = tf;
  p.widgets[1] = Widget::make(WidgetKind::Peak, 137, 148, 20, 30, {1, 1, 1, 1});  // middle 147, top 148
  s = io::snapWidget(p, 1, 4.0);
  EXPECT_EQ(s.widgets[1].x, 140.0);  // middle 147 -> 150
  EXPECT_EQ(s.widgets[1].y, 150.0);  // top 148 -> 0's bottom 150
  // Its left edge (137) is no snap line: a peak at 151 (middle 161) does not snap left to 150.
  p.widgets[1].x = 151;
  EXPECT_EQ(io::snapWidget(p, 1, 4.0).widgets[1].x, 151.0);
  // A solid snaps to a peak's middle.
  TransferFunction2D q;
  q.widgets.push_back(Widget::make(WidgetKind::Peak, 0, 0, 40, 40, {1, 1, 1, 1}));    // middle 20
  q.widgets.push_back(Widget::make(WidgetKind::Solid, 22, 20, 30, 10, {1, 1, 1, 1}));  // left 22, y 20..30
  s = io::snapWidget(q, 1, 3.0);
  EXPECT_EQ(s.widgets[1].x, 20.0);
  EXPECT_EQ(s.widgets[1].y, 20.0);  // 20 and 30 are 10 from the peak's top and bottom: no snap
  // Free snaps like solid.
  q.widgets[1].kind = WidgetKind::Free;
  EXPECT_EQ(io::snapWidget(q, 1, 3.0).widgets[1].x, 20.0);
  // Gauss never snaps, and nothing snaps to it.
  TransferFunction2D g = tf;
  g.widgets[1].kind = WidgetKind::Gauss;
  EXPECT_EQ(io::snapWidget(g, 1, 4.0).widgets[1], g.widgets[1]);
  g.widgets[1].kind = WidgetKind::Solid;
  g.widgets[0].kind = WidgetKind::Gauss;
  EXPECT_EQ(io::snapWidget(g, 1, 4.0).widgets[1], g.widgets[1]);
  EXPECT_THROW(io::snapWidget(tf, 2, 1.0), std::out_of_range);
}

TEST(TransferFunction2D, Convert1DIsExactInEveryRow) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<io::TransferFunction1D> tfs;
  for (const auto& name : io::transferFunctionPresetNames()) tfs.push_back(io::transferFunctionPreset(name));
  for (int t = 0; t < 10; ++t) {
    io::TransferFunction1D tf;
    const int n = 1 + static_cast<int>(u(rng) * 8);
    for (int i = 0; i < n; ++i)
      tf.points.push_back({u(rng) * 1.2 - 0.1, {u(rng), u(rng), u(rng), t % 3 == 0 && i % 2 ? 0.0 : u(rng)}});
    if (t == 4) tf.points.push_back(tf.points.back());  // a duplicate point
    if (t == 5) {  // a step
      auto p = tf.points.back();
      p.rgba = {1, 0, 1, 1};
      tf.points.push_back(p);
    }
    if (t == 6) {  // exactly on a bin centre
      tf.points.push_back({100.5 / 256, {0.1, 0.9, 0.5, 0.7}});
    }
    std::sort(tf.points.begin(), tf.points.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
    tfs.push_back(tf);
  }
  io::TransferFunction1D values;  // space values against a scan range
  values.space = io::TransferFunction1D::Space::Values;
  values.points = {{1000, {1, 0, 0, 0}}, {1500, {0, 1, 0, 0.5}}, {3000, {0, 0, 1, 1}}};
  tfs.push_back(values);
  for (std::size_t k = 0; k < tfs.size(); ++k) {
    SCOPED_TRACE(k);
    const double vmin = 500, vmax = 4000;
    const TransferFunction2D tf2 = io::fromTransferFunction1D(tfs[k], vmin, vmax);
    for (const Widget& w : tf2.widgets) EXPECT_EQ(w.kind, WidgetKind::Free);
    const auto lut = tf2.lookupTable();
    int bad = 0;
    for (int d = 0; d < 256; ++d) {
      const auto want = tfs[k].evaluate((d + 0.5) / 256.0, vmin, vmax);
      for (int g = 0; g < 256; ++g)
        for (int c = 0; c < 4; ++c)
          if (!(std::abs(lut[static_cast<std::size_t>(g) * 256 + d][c] - want[c]) <= 1e-6) && bad++ < 5)
            ADD_FAILURE() << "d " << d << " g " << g << " c " << c << ": " << lut[g * 256 + d][c] << " vs " << want[c];
    }
    EXPECT_EQ(bad, 0);
    // Through the file too.
    const TransferFunction2D back = io::parseTransferFunction2D(io::formatTransferFunction2D(tf2), "c.tf2d");
    const auto lut2 = back.lookupTable();
    for (std::size_t i = 0; i < lut.size(); i += 97)
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(lut2[i][c], lut[i][c], 1e-6);
  }
}

TEST(Tf2dFile, LoadsA1DDefinitionThroughTheConversion) {
  test::TempDir dir;
  const io::TransferFunction1D tf1 = io::transferFunctionPreset("part");
  io::writeTransferFunction1D(dir.file("a.tf1d"), tf1);
  const TransferFunction2D tf = io::loadTransferFunction2D(dir.file("a.tf1d"), 0, 1);
  EXPECT_EQ(tf, io::fromTransferFunction1D(tf1, 0, 1));
  io::writeTransferFunction2D(dir.file("b.tf2d"), tf);
  EXPECT_EQ(io::loadTransferFunction2D(dir.file("b.tf2d"), 0, 1).widgets.size(), tf.widgets.size());
}
