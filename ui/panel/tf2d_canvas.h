// The 2D transfer-function panel's drawing canvas as a model (thesis Appendix A.3-A.4, and the
// zoom of §5.2): an io::TransferFunction2D, the current tool, the selected widget, the drag in
// progress and the zoom view. The viewer draws it and feeds it mouse and key events; nothing here
// knows ImGui or GL, so every rule below is tested on its own (tests/ui/tf2d_canvas_test.cpp).
//
// Coordinates. Every point is in CANVAS units, as io/transfer_function_2d.h: x = 0..256 to the
// right (the first axis' bins), y = 0..256 from the TOP. The app turns a mouse position into canvas
// units through view(): fractions (u, v) of the canvas's screen rectangle (u right, v down, 0..1)
// -> view().toCanvas(u, v). Tolerances are in canvas units at zoom 1 and shrink with the zoom
// (times view().scale(), the visible size / 256), so they stay the same on screen.
//
// Hit test (hitTest): topmost widget first (the end of tf().widgets), in three passes, so a handle
// is never hidden by a widget on top of it:
//   1. vertex handles: |p - vertex| <= kHitTolerance * scale in x and in y;
//   2. edges: within kHitTolerance * scale of the edge line, inside the edge's extent;
//   3. interiors: Widget::contains.
// Vertex i: 0 upper-left, 1 upper-right, 2 lower-right, 3 lower-left (the order of Widget::rgba).
// Edge e joins vertices e and (e+1) % 4: 0 top, 1 right, 2 bottom, 3 left.
//
// Left button (mouseDown ... mouseUp):
//   - on empty canvas: places a widget of tool() centred on p, kDefaultSize * scale square, white,
//     alpha 1 (the thesis's "standard size, in white colour and full opacity"), clamped, then
//     snapped unless Shift; it becomes selected, and a drag that follows moves it;
//   - on an interior: drag = move; on a vertex: drag = resize that corner (both of its edges); on
//     an edge: drag = resize that edge only. The drag starts once the mouse has moved more than
//     kClickSlop * scale from the press; until then nothing changes.
//   - press and release without a drag on a widget (a click) selects it and posts a colour
//     request (takeColourRequest) for the colour dialogue: the whole widget, except on a Free
//     widget's vertex (that vertex) or edge (its two vertices), as A.4 part 4 says.
//   - Shared edges (A.3: "two snapped widgets can be resized simultaneously by grabbing the
//     overlapping edge"): when an edge is grabbed without Shift, every other widget with an edge
//     of the same orientation on the same line (within kSharedEdgeEpsilon) that overlaps it along
//     the line by more than that epsilon moves with it. Only snap edges count: a Peak's left and
//     right edges are not (it snaps by its middle), a Gauss has none.
// Snapping (unless Shift is held during the press or the move):
//   - move: io::snapWidget with tolerance kSnapTolerance * scale;
//   - resize: each moving edge snaps to the nearest snap line (io::snapWidget's lines: Solid and
//     Free all edges, Peak top, bottom and middle x, Gauss none) of a neighbouring widget (boxes
//     grown by the tolerance touch) within the tolerance; for a Peak's left or right edge its middle
//     is what snaps. The dragged widget and its shared-edge partners are not snap targets.
// Limits: width and height >= kMinSize. Solid, Peak and Free stay inside the canvas [0,256]^2
// (moves are clamped, a resized edge stops at the border); a Gauss may leave the canvas up to its
// centre (A.4 part 3: "can be moved over the borders of the histogram till its midpoint").
// Widgets that already lie outside (a converted 1D TF spans -1..257) stay so until edited.
// Right button: removes the topmost widget under p (any part). Middle button: drag pans the view.
// wheel(steps): adds steps * kWheelAlphaStep to the alpha of the selected ("last used") widget
// (every vertex of a Free widget), clamped to [0,1]; steps > 0 is more opaque.
// zoomWheel(p, steps): zooms by kZoomStep^steps about p (Ctrl + wheel in the viewer).
// Selection: the last widget placed, clicked, moved, resized or coloured; -1 for none. It follows
// its widget through deletions and z-order changes (a deleted selected widget leaves -1).
// Z-order: the list order, bottom first; bringToFront moves a widget to the end, sendToBack to 0.
// version(): incremented on every change of tf() (not of the view, tool or selection), so the
// viewer re-uploads the lookup table only when it changed.
// Errors: load() leaves everything unchanged when the file is broken (io::InputError propagates).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "ui/panel/hotkeys.h"

namespace ctvdb::panel {

struct Point {
  double x = 0, y = 0;
};

enum class MouseButton { Left, Right, Middle };

// The zoom rectangle of §5.2: a square [x0, x0 + size] x [y0, y0 + size] of the canvas shown in the
// whole canvas panel. size in [kMinViewSize, 256]; the square stays inside [0,256]^2.
struct CanvasView {
  static constexpr double kMinViewSize = 8.0;  // at most 32x zoom
  double x0 = 0, y0 = 0, size = 256;

  double scale() const { return size / 256.0; }  // 1 unzoomed, 0.5 at 2x
  double zoom() const { return 256.0 / size; }
  // Fractions of the panel (u right, v down, 0..1) <-> canvas units.
  Point toCanvas(double u, double v) const { return {x0 + u * size, y0 + v * size}; }
  std::array<double, 2> toFraction(const Point& p) const { return {(p.x - x0) / size, (p.y - y0) / size}; }
  bool visible(const Point& p) const { return p.x >= x0 && p.x <= x0 + size && p.y >= y0 && p.y <= y0 + size; }
  // The histogram texture's coordinates for drawing the zoomed background (u right, v down).
  std::array<double, 4> textureRect() const { return {x0 / 256.0, y0 / 256.0, (x0 + size) / 256.0, (y0 + size) / 256.0}; }

  // Zooms by `factor` (> 1 in) keeping the canvas point p where it is on screen, then clamps.
  void zoomAbout(const Point& p, double factor);
  // Moves the visible square by (dx, dy) canvas units, clamped to the canvas.
  void pan(double dx, double dy);
  void reset() { *this = CanvasView{}; }
  void clamp();
};

enum class HitPart { None, Vertex, Edge, Interior };

struct Hit {
  int widget = -1;  // index into tf().widgets, -1 for empty canvas
  HitPart part = HitPart::None;
  int index = -1;   // the vertex 0..3 or edge 0..3, -1 for Interior / None
  bool operator==(const Hit& o) const { return widget == o.widget && part == o.part && index == o.index; }
};

// The colour dialogue's job: which widget, which of its vertices (bit i = vertex i; 0xF = all),
// and the colour to start from (the first selected vertex's).
struct ColourRequest {
  int widget = -1;
  unsigned vertexMask = 0xF;
  std::array<double, 4> rgba{};
};

enum class DragKind { None, Pending, Move, Vertex, Edge, Pan };

// A line the viewer may draw when help lines are on: the full canvas width (vertical = false, at
// y = at) or height (vertical = true, at x = at), through a widget edge.
struct HelpLine {
  bool vertical = false;
  double at = 0;
  bool operator==(const HelpLine& o) const { return vertical == o.vertical && at == o.at; }
};

// What key() did: the action bound to the key (Action::None if none) and whether the canvas
// carried it out itself (tools, Clear, help lines, zoom, delete, z-order, nudge, cancel). Actions
// the canvas cannot do alone (load/save dialogues, Convert 1D TF, mode switch, colourise, the
// viewer's own) come back with handled = false for the app.
struct KeyResult {
  Action action = Action::None;
  bool handled = false;
};

class Tf2dCanvas {
 public:
  static constexpr double kDefaultSize = 32.0;        // a new widget's side, canvas units at zoom 1
  static constexpr double kMinSize = 1.0;             // smallest width / height, canvas units (one bin)
  static constexpr double kHitTolerance = 3.0;        // handle grab distance at zoom 1
  static constexpr double kSnapTolerance = 4.0;       // snap distance at zoom 1
  static constexpr double kClickSlop = 1.0;           // movement below this is a click, at zoom 1
  static constexpr double kSharedEdgeEpsilon = 1e-6;  // "on the same line"
  static constexpr double kWheelAlphaStep = 0.05;     // alpha per wheel step
  static constexpr double kZoomStep = 1.25;           // zoom factor per wheel step / Ctrl+Plus
  static constexpr double kNudge = 1.0;               // arrow key move, canvas units (times scale)

  Tf2dCanvas() = default;
  explicit Tf2dCanvas(io::TransferFunction2D tf) : tf_(std::move(tf)) {}

  const io::TransferFunction2D& tf() const { return tf_; }
  // Replaces the function (e.g. from a session); clears selection and drag; version() + 1.
  void setTransferFunction(io::TransferFunction2D tf);
  std::uint64_t version() const { return version_; }

  io::WidgetKind tool() const { return tool_; }
  void setTool(io::WidgetKind kind) { tool_ = kind; }
  int selected() const { return selected_; }
  void select(int widget);  // -1 or a valid index; std::out_of_range otherwise
  bool helpLinesShown() const { return helpLines_; }
  void setHelpLinesShown(bool on) { helpLines_ = on; }
  // Lines through every widget's four edges, deduplicated, verticals first, each sorted.
  std::vector<HelpLine> helpLines() const;

  const CanvasView& view() const { return view_; }
  CanvasView& view() { return view_; }

  Hit hitTest(const Point& p) const;

  // Mouse input, canvas units. shift: the Shift key is held (no snapping, no shared edges).
  void mouseDown(const Point& p, MouseButton button, bool shift);
  void mouseMove(const Point& p, bool shift);
  void mouseUp(const Point& p);
  DragKind dragKind() const { return drag_.kind; }
  // Undoes the drag in progress (a widget placed by its press is removed again).
  void cancelDrag();
  // Alpha of the selected widget; false (and no change) when none is selected.
  bool wheel(double steps);
  void zoomWheel(const Point& p, double steps) { view_.zoomAbout(p, std::pow(kZoomStep, steps)); }

  // The colour request posted by the last click, once.
  std::optional<ColourRequest> takeColourRequest();
  // Sets the colour of the given vertices of a widget (Solid, Peak and Gauss always all four).
  void setColour(int widget, unsigned vertexMask, const std::array<double, 4>& rgba);
  // Sets the colour of the target of the last colour request, or of the whole selected widget;
  // false when there is neither.
  bool setColour(const std::array<double, 4>& rgba);

  KeyResult key(Key key, Mods mods);

  // Editing, each version() + 1 when it changes something.
  int addWidget(const io::Widget& widget);  // on top; selects it; returns its index
  void removeWidget(int widget);            // std::out_of_range for a bad index
  void bringToFront(int widget);
  void sendToBack(int widget);
  void nudge(double dx, double dy);         // the selected widget, clamped and not snapped
  void clear();                             // A.3 "Clear"

  // A.3 Load / Save / Convert 1D TF. load: a .tf2d, or a .tf1d converted (io::loadTransferFunction2D).
  void load(const std::string& path, double vmin, double vmax);
  void save(const std::string& path) const;  // atomic; io::OutputError
  void convertTf1d(const io::TransferFunction1D& tf, double vmin, double vmax);

 private:
  struct Partner {
    int widget, edge;
    double x, y, w, h;  // its box at the press
  };
  struct Drag {
    DragKind kind = DragKind::None;
    Hit hit;
    Point press;
    bool placed = false;   // the press placed the widget
    bool shift = false;
    io::Widget start;      // the dragged widget at the press
    std::vector<Partner> partners;
    io::TransferFunction2D before;  // for cancelDrag
    CanvasView viewAtPress;
  };

  void changed() { ++version_; }
  // Follows selection and colour target through a reordering: newIndex[old] (-1: gone).
  void remap(const std::vector<int>& newIndex);
  void applyDrag(const Point& p, bool shift);
  void resizeEdges(const Point& delta, bool moveX, int xEdge, bool moveY, int yEdge, bool shift);
  std::vector<Partner> sharedEdgePartners(int widget, int edge) const;
  double snapCoordinate(double value, bool vertical, const std::vector<int>& exclude, const io::Widget& box) const;

  io::TransferFunction2D tf_;
  io::WidgetKind tool_ = io::WidgetKind::Solid;
  int selected_ = -1;
  bool helpLines_ = false;
  CanvasView view_;
  Drag drag_;
  bool lastShift_ = false;
  std::optional<ColourRequest> colourRequest_;
  ColourRequest colourTarget_;  // the last request's target; widget -1 when none
  std::uint64_t version_ = 0;
};

}  // namespace ctvdb::panel
