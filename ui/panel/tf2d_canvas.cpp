#include "ui/panel/tf2d_canvas.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ctvdb::panel {
namespace {

constexpr double kCanvas = io::kTf2dSize;

using io::Widget;
using io::WidgetKind;

std::array<Point, 4> vertices(const Widget& w) {
  return {Point{w.x, w.y}, Point{w.x + w.w, w.y}, Point{w.x + w.w, w.y + w.h}, Point{w.x, w.y + w.h}};
}

bool edgeVertical(int edge) { return edge == 1 || edge == 3; }
bool edgeIsLow(int edge) { return edge == 0 || edge == 3; }  // top or left

double edgeCoordinate(const Widget& w, int edge) {
  switch (edge) {
    case 0: return w.y;
    case 1: return w.x + w.w;
    case 2: return w.y + w.h;
    default: return w.x;
  }
}

// The coordinate of the edge opposite `edge`.
double oppositeCoordinate(const Widget& w, int edge) { return edgeCoordinate(w, (edge + 2) % 4); }

void setEdge(Widget& w, int edge, double pos) {
  switch (edge) {
    case 0: {
      const double bottom = w.y + w.h;
      w.y = pos;
      w.h = bottom - pos;
      break;
    }
    case 1: w.w = pos - w.x; break;
    case 2: w.h = pos - w.y; break;
    default: {
      const double right = w.x + w.w;
      w.x = pos;
      w.w = right - pos;
      break;
    }
  }
}

// Edges that are snap lines (io::snapWidget's rule): Solid and Free all, Peak top and bottom.
bool isSnapEdge(const Widget& w, int edge) {
  switch (w.kind) {
    case WidgetKind::Solid:
    case WidgetKind::Free: return true;
    case WidgetKind::Peak: return !edgeVertical(edge);
    case WidgetKind::Gauss: return false;
  }
  return false;
}

// io::snapWidget's snap lines of a widget: vertical lines (x) or horizontal lines (y).
std::vector<double> snapLines(const Widget& w, bool vertical) {
  switch (w.kind) {
    case WidgetKind::Solid:
    case WidgetKind::Free:
      return vertical ? std::vector<double>{w.x, w.x + w.w} : std::vector<double>{w.y, w.y + w.h};
    case WidgetKind::Peak:
      return vertical ? std::vector<double>{w.x + 0.5 * w.w} : std::vector<double>{w.y, w.y + w.h};
    case WidgetKind::Gauss: break;
  }
  return {};
}

bool boxesTouch(const Widget& a, const Widget& b, double tol) {
  return !(a.x - tol > b.x + b.w || b.x - tol > a.x + a.w || a.y - tol > b.y + b.h || b.y - tol > a.y + a.h);
}

// Moves are clamped so the widget stays on the canvas (a Gauss up to its centre).
void clampMove(Widget& w) {
  if (w.kind == WidgetKind::Gauss) {
    w.x = std::clamp(w.x, -0.5 * w.w, kCanvas - 0.5 * w.w);
    w.y = std::clamp(w.y, -0.5 * w.h, kCanvas - 0.5 * w.h);
    return;
  }
  const double loX = std::min(0.0, kCanvas - w.w), hiX = std::max(0.0, kCanvas - w.w);
  const double loY = std::min(0.0, kCanvas - w.h), hiY = std::max(0.0, kCanvas - w.h);
  w.x = std::clamp(w.x, loX, hiX);
  w.y = std::clamp(w.y, loY, hiY);
}

// The allowed range of edge `edge` of w (its opposite edge fixed): minimum size and canvas.
void edgeRange(const Widget& w, int edge, double* lo, double* hi) {
  const double opp = oppositeCoordinate(w, edge);
  if (edgeIsLow(edge)) {
    *lo = -std::numeric_limits<double>::infinity();
    *hi = opp - Tf2dCanvas::kMinSize;
  } else {
    *lo = opp + Tf2dCanvas::kMinSize;
    *hi = std::numeric_limits<double>::infinity();
  }
  if (w.kind == WidgetKind::Gauss) {
    // The centre (pos + opp) / 2 stays in [0, 256].
    *lo = std::max(*lo, -opp);
    *hi = std::min(*hi, 2 * kCanvas - opp);
  } else {
    *lo = std::max(*lo, 0.0);
    *hi = std::min(*hi, kCanvas);
  }
}

}  // namespace

// ---- the view ----

void CanvasView::clamp() {
  size = std::clamp(size, kMinViewSize, kCanvas);
  x0 = std::clamp(x0, 0.0, kCanvas - size);
  y0 = std::clamp(y0, 0.0, kCanvas - size);
}

void CanvasView::zoomAbout(const Point& p, double factor) {
  if (!(factor > 0)) return;
  const double newSize = std::clamp(size / factor, kMinViewSize, kCanvas);
  x0 = p.x - (p.x - x0) * newSize / size;
  y0 = p.y - (p.y - y0) * newSize / size;
  size = newSize;
  clamp();
}

void CanvasView::pan(double dx, double dy) {
  x0 += dx;
  y0 += dy;
  clamp();
}

// ---- state ----

void Tf2dCanvas::setTransferFunction(io::TransferFunction2D tf) {
  tf_ = std::move(tf);
  selected_ = -1;
  colourTarget_ = ColourRequest{};
  colourTarget_.widget = -1;
  colourRequest_.reset();
  drag_ = Drag{};
  changed();
}

void Tf2dCanvas::select(int widget) {
  if (widget < -1 || widget >= static_cast<int>(tf_.widgets.size()))
    throw std::out_of_range("Tf2dCanvas::select: no widget " + std::to_string(widget));
  selected_ = widget;
}

std::vector<HelpLine> Tf2dCanvas::helpLines() const {
  std::vector<double> xs, ys;
  for (const Widget& w : tf_.widgets) {
    xs.push_back(w.x);
    xs.push_back(w.x + w.w);
    ys.push_back(w.y);
    ys.push_back(w.y + w.h);
  }
  std::vector<HelpLine> out;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double>& v = pass == 0 ? xs : ys;
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    for (double a : v) out.push_back({pass == 0, a});
  }
  return out;
}

// ---- hit test ----

Hit Tf2dCanvas::hitTest(const Point& p) const {
  const double tol = kHitTolerance * view_.scale();
  const int n = static_cast<int>(tf_.widgets.size());
  for (int i = n - 1; i >= 0; --i) {
    const auto vs = vertices(tf_.widgets[static_cast<std::size_t>(i)]);
    int best = -1;
    double bestD = 0;
    for (int v = 0; v < 4; ++v) {
      const double d = std::max(std::abs(p.x - vs[v].x), std::abs(p.y - vs[v].y));
      if (d <= tol && (best < 0 || d < bestD)) {
        best = v;
        bestD = d;
      }
    }
    if (best >= 0) return {i, HitPart::Vertex, best};
  }
  for (int i = n - 1; i >= 0; --i) {
    const Widget& w = tf_.widgets[static_cast<std::size_t>(i)];
    int best = -1;
    double bestD = 0;
    for (int e = 0; e < 4; ++e) {
      double d;
      bool inside;
      if (edgeVertical(e)) {
        d = std::abs(p.x - edgeCoordinate(w, e));
        inside = p.y >= w.y && p.y <= w.y + w.h;
      } else {
        d = std::abs(p.y - edgeCoordinate(w, e));
        inside = p.x >= w.x && p.x <= w.x + w.w;
      }
      if (inside && d <= tol && (best < 0 || d < bestD)) {
        best = e;
        bestD = d;
      }
    }
    if (best >= 0) return {i, HitPart::Edge, best};
  }
  for (int i = n - 1; i >= 0; --i)
    if (tf_.widgets[static_cast<std::size_t>(i)].contains(p.x, p.y)) return {i, HitPart::Interior, -1};
  return {};
}

// ---- mouse ----

void Tf2dCanvas::mouseDown(const Point& p, MouseButton button, bool shift) {
  if (drag_.kind != DragKind::None) return;  // one drag at a time
  if (button == MouseButton::Right) {
    const Hit hit = hitTest(p);
    if (hit.widget >= 0) removeWidget(hit.widget);
    return;
  }
  if (button == MouseButton::Middle) {
    drag_ = Drag{};
    drag_.kind = DragKind::Pan;
    drag_.press = p;
    drag_.viewAtPress = view_;
    return;
  }
  Drag d;
  d.press = p;
  d.shift = shift;
  d.before = tf_;
  d.kind = DragKind::Pending;
  Hit hit = hitTest(p);
  if (hit.widget < 0) {
    const double side = kDefaultSize * view_.scale();
    Widget w = Widget::make(tool_, p.x - 0.5 * side, p.y - 0.5 * side, side, side, {1, 1, 1, 1});
    clampMove(w);
    tf_.widgets.push_back(w);
    const int index = static_cast<int>(tf_.widgets.size()) - 1;
    if (!shift) {
      tf_ = io::snapWidget(tf_, index, kSnapTolerance * view_.scale());
      clampMove(tf_.widgets.back());
    }
    selected_ = index;
    changed();
    d.placed = true;
    hit = {index, HitPart::Interior, -1};
  } else {
    selected_ = hit.widget;
    if (hit.part == HitPart::Edge && !shift) d.partners = sharedEdgePartners(hit.widget, hit.index);
  }
  d.hit = hit;
  d.start = tf_.widgets[static_cast<std::size_t>(hit.widget)];
  drag_ = std::move(d);
  lastShift_ = shift;
}

void Tf2dCanvas::mouseMove(const Point& p, bool shift) {
  lastShift_ = shift;
  switch (drag_.kind) {
    case DragKind::None: return;
    case DragKind::Pan: {
      // p is in the current view's canvas units; express it in the view at the press.
      const auto f = view_.toFraction(p);
      const Point q = drag_.viewAtPress.toCanvas(f[0], f[1]);
      view_ = drag_.viewAtPress;
      view_.pan(drag_.press.x - q.x, drag_.press.y - q.y);
      return;
    }
    case DragKind::Pending: {
      const double slop = kClickSlop * view_.scale();
      if (std::max(std::abs(p.x - drag_.press.x), std::abs(p.y - drag_.press.y)) <= slop) return;
      drag_.kind = drag_.hit.part == HitPart::Vertex ? DragKind::Vertex
                   : drag_.hit.part == HitPart::Edge ? DragKind::Edge
                                                     : DragKind::Move;
      break;
    }
    default: break;
  }
  applyDrag(p, shift || drag_.shift);
}

void Tf2dCanvas::mouseUp(const Point& p) {
  if (drag_.kind == DragKind::None) return;
  mouseMove(p, lastShift_);
  if (drag_.kind == DragKind::Pending && !drag_.placed) {
    // A click: the colour dialogue for the widget, a Free widget's vertex or edge.
    const int i = drag_.hit.widget;
    const Widget& w = tf_.widgets[static_cast<std::size_t>(i)];
    ColourRequest r;
    r.widget = i;
    r.vertexMask = 0xF;
    if (w.kind == WidgetKind::Free) {
      if (drag_.hit.part == HitPart::Vertex) r.vertexMask = 1u << drag_.hit.index;
      if (drag_.hit.part == HitPart::Edge) r.vertexMask = (1u << drag_.hit.index) | (1u << ((drag_.hit.index + 1) % 4));
    }
    int first = 0;
    while (!(r.vertexMask & (1u << first))) ++first;
    r.rgba = w.rgba[static_cast<std::size_t>(first)];
    colourRequest_ = r;
    colourTarget_ = r;
  }
  drag_ = Drag{};
}

void Tf2dCanvas::cancelDrag() {
  if (drag_.kind == DragKind::None) return;
  if (drag_.kind == DragKind::Pan) {
    view_ = drag_.viewAtPress;
  } else if (!(drag_.before == tf_)) {
    tf_ = drag_.before;
    if (drag_.placed || selected_ >= static_cast<int>(tf_.widgets.size())) selected_ = -1;
    changed();
  } else if (drag_.placed) {
    selected_ = -1;
  }
  drag_ = Drag{};
}

void Tf2dCanvas::applyDrag(const Point& p, bool shift) {
  const Point delta{p.x - drag_.press.x, p.y - drag_.press.y};
  const int i = drag_.hit.widget;
  if (drag_.kind == DragKind::Move) {
    Widget w = drag_.start;
    w.x += delta.x;
    w.y += delta.y;
    clampMove(w);
    io::TransferFunction2D next = tf_;
    next.widgets[static_cast<std::size_t>(i)] = w;
    if (!shift) {
      next = io::snapWidget(next, i, kSnapTolerance * view_.scale());
      clampMove(next.widgets[static_cast<std::size_t>(i)]);
    }
    if (!(next == tf_)) {
      tf_ = std::move(next);
      changed();
    }
    return;
  }
  if (drag_.kind == DragKind::Vertex) {
    const int v = drag_.hit.index;
    const int xEdge = (v == 0 || v == 3) ? 3 : 1;
    const int yEdge = (v == 0 || v == 1) ? 0 : 2;
    resizeEdges(delta, true, xEdge, true, yEdge, shift);
  } else if (drag_.kind == DragKind::Edge) {
    const int e = drag_.hit.index;
    if (edgeVertical(e))
      resizeEdges(delta, true, e, false, 0, shift);
    else
      resizeEdges(delta, false, 0, true, e, shift);
  }
}

void Tf2dCanvas::resizeEdges(const Point& delta, bool moveX, int xEdge, bool moveY, int yEdge, bool shift) {
  const int i = drag_.hit.widget;
  std::vector<int> exclude{i};
  for (const Partner& q : drag_.partners) exclude.push_back(q.widget);
  io::TransferFunction2D next = tf_;
  Widget w = drag_.start;
  for (int axis = 0; axis < 2; ++axis) {
    if (axis == 0 ? !moveX : !moveY) continue;
    const int edge = axis == 0 ? xEdge : yEdge;
    const bool vertical = axis == 0;
    double pos = edgeCoordinate(drag_.start, edge) + (vertical ? delta.x : delta.y);
    // The allowed range for the widget and every partner.
    double lo, hi;
    edgeRange(w, edge, &lo, &hi);
    for (const Partner& q : drag_.partners) {
      Widget pw = next.widgets[static_cast<std::size_t>(q.widget)];
      pw.x = q.x, pw.y = q.y, pw.w = q.w, pw.h = q.h;
      double plo, phi;
      edgeRange(pw, q.edge, &plo, &phi);
      lo = std::max(lo, plo);
      hi = std::min(hi, phi);
    }
    if (lo > hi) continue;  // cannot move at all
    if (!shift && w.kind != WidgetKind::Gauss) {
      Widget tentative = w;
      setEdge(tentative, edge, std::clamp(pos, lo, hi));
      const double opp = oppositeCoordinate(w, edge);
      if (w.kind == WidgetKind::Peak && vertical) {
        // A Peak snaps by its middle.
        const double mid = 0.5 * (pos + opp);
        const double snapped = snapCoordinate(mid, true, exclude, tentative);
        pos = 2 * snapped - opp;
      } else {
        pos = snapCoordinate(pos, vertical, exclude, tentative);
      }
    }
    pos = std::clamp(pos, lo, hi);
    setEdge(w, edge, pos);
    for (const Partner& q : drag_.partners) {
      Widget& pw = next.widgets[static_cast<std::size_t>(q.widget)];
      pw.x = q.x, pw.y = q.y, pw.w = q.w, pw.h = q.h;
      setEdge(pw, q.edge, pos);
    }
  }
  next.widgets[static_cast<std::size_t>(i)] = w;
  if (!(next == tf_)) {
    tf_ = std::move(next);
    changed();
  }
}

std::vector<Tf2dCanvas::Partner> Tf2dCanvas::sharedEdgePartners(int widget, int edge) const {
  std::vector<Partner> out;
  const Widget& me = tf_.widgets[static_cast<std::size_t>(widget)];
  if (!isSnapEdge(me, edge)) return out;
  const double line = edgeCoordinate(me, edge);
  const bool vertical = edgeVertical(edge);
  const double a0 = vertical ? me.y : me.x, a1 = vertical ? me.y + me.h : me.x + me.w;
  for (int j = 0; j < static_cast<int>(tf_.widgets.size()); ++j) {
    if (j == widget) continue;
    const Widget& o = tf_.widgets[static_cast<std::size_t>(j)];
    const double b0 = vertical ? o.y : o.x, b1 = vertical ? o.y + o.h : o.x + o.w;
    if (std::min(a1, b1) - std::max(a0, b0) <= kSharedEdgeEpsilon) continue;
    for (int e = 0; e < 4; ++e) {
      if (edgeVertical(e) != vertical || !isSnapEdge(o, e)) continue;
      if (std::abs(edgeCoordinate(o, e) - line) <= kSharedEdgeEpsilon) {
        out.push_back({j, e, o.x, o.y, o.w, o.h});
        break;
      }
    }
  }
  return out;
}

double Tf2dCanvas::snapCoordinate(double value, bool vertical, const std::vector<int>& exclude,
                                  const io::Widget& box) const {
  const double tol = kSnapTolerance * view_.scale();
  double best = value, bestD = std::numeric_limits<double>::infinity();
  for (int j = 0; j < static_cast<int>(tf_.widgets.size()); ++j) {
    if (std::find(exclude.begin(), exclude.end(), j) != exclude.end()) continue;
    const Widget& o = tf_.widgets[static_cast<std::size_t>(j)];
    if (!boxesTouch(box, o, tol)) continue;
    for (double line : snapLines(o, vertical)) {
      const double d = std::abs(line - value);
      if (d <= tol && d < bestD) {
        best = line;
        bestD = d;
      }
    }
  }
  return best;
}

// ---- editing ----

void Tf2dCanvas::remap(const std::vector<int>& newIndex) {
  auto map = [&](int i) { return i < 0 || i >= static_cast<int>(newIndex.size()) ? -1 : newIndex[static_cast<std::size_t>(i)]; };
  selected_ = map(selected_);
  colourTarget_.widget = map(colourTarget_.widget);
  if (colourRequest_) {
    colourRequest_->widget = map(colourRequest_->widget);
    if (colourRequest_->widget < 0) colourRequest_.reset();
  }
}

int Tf2dCanvas::addWidget(const io::Widget& widget) {
  drag_ = Drag{};
  tf_.widgets.push_back(widget);
  selected_ = static_cast<int>(tf_.widgets.size()) - 1;
  changed();
  return selected_;
}

void Tf2dCanvas::removeWidget(int widget) {
  const int n = static_cast<int>(tf_.widgets.size());
  if (widget < 0 || widget >= n) throw std::out_of_range("Tf2dCanvas::removeWidget: no widget " + std::to_string(widget));
  drag_ = Drag{};
  std::vector<int> newIndex(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) newIndex[static_cast<std::size_t>(j)] = j < widget ? j : j == widget ? -1 : j - 1;
  tf_.widgets.erase(tf_.widgets.begin() + widget);
  remap(newIndex);
  changed();
}

void Tf2dCanvas::bringToFront(int widget) {
  const int n = static_cast<int>(tf_.widgets.size());
  if (widget < 0 || widget >= n) throw std::out_of_range("Tf2dCanvas::bringToFront: no widget " + std::to_string(widget));
  if (widget == n - 1) return;
  drag_ = Drag{};
  std::vector<int> newIndex(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) newIndex[static_cast<std::size_t>(j)] = j < widget ? j : j == widget ? n - 1 : j - 1;
  std::rotate(tf_.widgets.begin() + widget, tf_.widgets.begin() + widget + 1, tf_.widgets.end());
  remap(newIndex);
  changed();
}

void Tf2dCanvas::sendToBack(int widget) {
  const int n = static_cast<int>(tf_.widgets.size());
  if (widget < 0 || widget >= n) throw std::out_of_range("Tf2dCanvas::sendToBack: no widget " + std::to_string(widget));
  if (widget == 0) return;
  drag_ = Drag{};
  std::vector<int> newIndex(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) newIndex[static_cast<std::size_t>(j)] = j > widget ? j : j == widget ? 0 : j + 1;
  std::rotate(tf_.widgets.begin(), tf_.widgets.begin() + widget, tf_.widgets.begin() + widget + 1);
  remap(newIndex);
  changed();
}

void Tf2dCanvas::nudge(double dx, double dy) {
  if (selected_ < 0 || selected_ >= static_cast<int>(tf_.widgets.size())) return;
  Widget& w = tf_.widgets[static_cast<std::size_t>(selected_)];
  const Widget before = w;
  w.x += dx;
  w.y += dy;
  clampMove(w);
  if (!(w == before)) changed();
}

void Tf2dCanvas::clear() {
  drag_ = Drag{};
  if (tf_.widgets.empty()) return;
  tf_.widgets.clear();
  remap({});
  changed();
}

void Tf2dCanvas::load(const std::string& path, double vmin, double vmax) {
  setTransferFunction(io::loadTransferFunction2D(path, vmin, vmax));  // throws before any change
}

void Tf2dCanvas::save(const std::string& path) const { io::writeTransferFunction2D(path, tf_); }

void Tf2dCanvas::convertTf1d(const io::TransferFunction1D& tf, double vmin, double vmax) {
  setTransferFunction(io::fromTransferFunction1D(tf, vmin, vmax));
}

}  // namespace ctvdb::panel
