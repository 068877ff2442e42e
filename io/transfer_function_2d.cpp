#include "io/transfer_function_2d.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Listing 3.1 writes positions with %f; keep that where it is exact, else the shortest exact form.
std::string formatPosition(double v) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  if (std::strtod(buf, nullptr) == v) return buf;
  return shortest(v);
}

std::string formatColour(double c) {
  const double s = c * 255.0;
  const double r = std::round(s);
  if (r / 255.0 == c) return shortest(r);
  return shortest(s);
}

bool parseDouble(const std::string& s, double* out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e;
}

double normalizedX(const TransferFunction1D& tf, double x, double vmin, double vmax) {
  if (tf.space == TransferFunction1D::Space::Normalized) return x;
  const double range = vmax - vmin;
  if (!(range > 0)) return x <= vmin ? 0.0 : 1.0;  // as TransferFunction1D::evaluate does
  return (x - vmin) / range;
}

}  // namespace

Widget Widget::make(WidgetKind kind, double x, double y, double w, double h, const std::array<double, 4>& rgba) {
  Widget wd;
  wd.kind = kind;
  wd.x = x;
  wd.y = y;
  wd.w = w;
  wd.h = h;
  wd.rgba = {rgba, rgba, rgba, rgba};
  return wd;
}

std::array<double, 4> Widget::evaluate(double px, double py) const {
  if (!contains(px, py)) return {0, 0, 0, 0};
  const double u = (px - x) / w, v = (py - y) / h;
  std::array<double, 4> c = rgba[0];
  switch (kind) {
    case WidgetKind::Solid:
      break;
    case WidgetKind::Peak:
      c[3] *= 1.0 - std::abs(2.0 * u - 1.0);
      break;
    case WidgetKind::Gauss: {
      const double dx = 2.0 * u - 1.0, dy = 2.0 * v - 1.0;  // (px - cx) / (w/2), (py - cy) / (h/2)
      c[3] *= std::exp(-kGaussK * (dx * dx + dy * dy));
      break;
    }
    case WidgetKind::Free:
      for (int k = 0; k < 4; ++k) {
        const double top = rgba[0][k] + u * (rgba[1][k] - rgba[0][k]);
        const double bottom = rgba[3][k] + u * (rgba[2][k] - rgba[3][k]);
        c[k] = top + v * (bottom - top);
      }
      break;
  }
  return c;
}

std::array<double, 4> TransferFunction2D::evaluate(double px, double py) const {
  double acc[4] = {0, 0, 0, 0};
  std::array<double, 3> topColour{0, 0, 0};
  for (const Widget& wd : widgets) {
    if (!wd.contains(px, py)) continue;
    const auto c = wd.evaluate(px, py);
    const double a = c[3];
    for (int k = 0; k < 3; ++k) acc[k] = a * c[k] + (1.0 - a) * acc[k];
    acc[3] = a + (1.0 - a) * acc[3];
    topColour = {c[0], c[1], c[2]};
  }
  if (acc[3] > 0) return {acc[0] / acc[3], acc[1] / acc[3], acc[2] / acc[3], acc[3]};
  return {topColour[0], topColour[1], topColour[2], 0.0};
}

std::vector<std::array<float, 4>> TransferFunction2D::lookupTable() const {
  std::vector<std::array<float, 4>> lut(static_cast<std::size_t>(kTf2dSize) * kTf2dSize);
  for (int g = 0; g < kTf2dSize; ++g)
    for (int d = 0; d < kTf2dSize; ++d) {
      const auto c = evaluate(d + 0.5, kTf2dSize - 0.5 - g);
      auto& e = lut[static_cast<std::size_t>(g) * kTf2dSize + d];
      for (int k = 0; k < 4; ++k) e[k] = static_cast<float>(c[k]);
    }
  return lut;
}

// ---- snapping ----

namespace {

struct SnapLines {
  std::vector<double> xs, ys;
};

SnapLines snapLines(const Widget& wd) {
  switch (wd.kind) {
    case WidgetKind::Solid:
    case WidgetKind::Free:
      return {{wd.x, wd.x + wd.w}, {wd.y, wd.y + wd.h}};
    case WidgetKind::Peak:
      return {{wd.x + 0.5 * wd.w}, {wd.y, wd.y + wd.h}};
    case WidgetKind::Gauss:
      break;
  }
  return {};
}

// The smallest shift (|shift| <= tol) that puts one of `own` on one of `other`; false if none.
bool bestShift(const std::vector<double>& own, const std::vector<double>& other, double tol, double* best) {
  bool found = false;
  for (double a : own)
    for (double b : other) {
      const double d = b - a;
      if (std::abs(d) <= tol && (!found || std::abs(d) < std::abs(*best))) {
        *best = d;
        found = true;
      }
    }
  return found;
}

}  // namespace

TransferFunction2D snapWidget(const TransferFunction2D& tf, int index, double tolerance) {
  if (index < 0 || index >= static_cast<int>(tf.widgets.size()))
    throw std::out_of_range("snapWidget: no widget " + std::to_string(index));
  TransferFunction2D out = tf;
  Widget& me = out.widgets[static_cast<std::size_t>(index)];
  if (me.kind == WidgetKind::Gauss || !(tolerance >= 0)) return out;
  const SnapLines mine = snapLines(me);
  double bestX = 0, bestY = 0;
  bool haveX = false, haveY = false;
  for (int i = 0; i < static_cast<int>(tf.widgets.size()); ++i) {
    if (i == index) continue;
    const Widget& o = tf.widgets[static_cast<std::size_t>(i)];
    // Only neighbours: the boxes, grown by the tolerance, must touch.
    if (me.x - tolerance > o.x + o.w || o.x - tolerance > me.x + me.w || me.y - tolerance > o.y + o.h ||
        o.y - tolerance > me.y + me.h)
      continue;
    const SnapLines theirs = snapLines(o);
    double dx = 0, dy = 0;
    if (bestShift(mine.xs, theirs.xs, tolerance, &dx) && (!haveX || std::abs(dx) < std::abs(bestX))) {
      bestX = dx;
      haveX = true;
    }
    if (bestShift(mine.ys, theirs.ys, tolerance, &dy) && (!haveY || std::abs(dy) < std::abs(bestY))) {
      bestY = dy;
      haveY = true;
    }
  }
  if (haveX) me.x += bestX;
  if (haveY) me.y += bestY;
  return out;
}

// ---- conversion ----

TransferFunction2D fromTransferFunction1D(const TransferFunction1D& tf, double vmin, double vmax) {
  TransferFunction2D out;
  if (tf.points.empty()) return out;
  const double n = kTf2dSize;
  std::vector<double> xs;  // canvas x of each point: 256 t exactly (a power of two)
  for (const ControlPoint& p : tf.points) xs.push_back(n * normalizedX(tf, p.x, vmin, vmax));
  // Before the first point: its colour (the 1D function is constant there).
  {
    const double x0 = std::min(0.0, xs.front()) - 1.0;
    out.widgets.push_back(Widget::make(WidgetKind::Free, x0, 0.0, xs.front() - x0, n, tf.points.front().rgba));
  }
  for (std::size_t i = 0; i + 1 < tf.points.size(); ++i) {
    const double w = xs[i + 1] - xs[i];
    if (!(w > 0)) continue;  // a step: the later point wins, as in 1D
    Widget wd = Widget::make(WidgetKind::Free, xs[i], 0.0, w, n, tf.points[i].rgba);
    wd.rgba[1] = wd.rgba[2] = tf.points[i + 1].rgba;  // right vertices
    out.widgets.push_back(wd);
  }
  {
    const double x1 = std::max(n, xs.back()) + 1.0;
    out.widgets.push_back(Widget::make(WidgetKind::Free, xs.back(), 0.0, x1 - xs.back(), n, tf.points.back().rgba));
  }
  return out;
}

// ---- the file format ----

namespace {

struct Token {
  std::string text;
  int line;
};

// The words of a .tfd file with their lines, read one by one; errors name the file and the line.
class TokenReader {
 public:
  TokenReader(const std::string& text, std::string nameForErrors) : name_(std::move(nameForErrors)) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      ++lastLine_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream words(line);
      for (std::string s; words >> s;) tokens_.push_back({s, lastLine_});
    }
    if (lastLine_ == 0) lastLine_ = 1;
  }

  bool atEnd() const { return pos_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[pos_]; }
  bool peekIs(const std::string& word) const { return !atEnd() && peek().text == word; }
  // The line of the next word (the last line at the end).
  int line() const { return atEnd() ? lastLine_ : peek().line; }
  void skip() { ++pos_; }

  [[noreturn]] void fail(const std::string& what, int line) const {
    throw InputError(name_, "line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void failHere(const std::string& what) const { fail(what, line()); }

  // The next word, which must be `word`; `what` names it in the error.
  void expect(const std::string& word, const std::string& what) {
    if (atEnd()) failHere("expected " + what + ", got the end of the file");
    if (peek().text != word) failHere("expected " + what + ", got '" + peek().text + "'");
    skip();
  }
  // The next word as a finite number.
  double number(const std::string& what) {
    if (atEnd()) failHere("expected " + what + ", got the end of the file");
    double v;
    if (!parseDouble(peek().text, &v)) failHere("bad number for " + what + ": '" + peek().text + "'");
    if (!std::isfinite(v)) failHere(what + " is not finite: '" + peek().text + "'");
    skip();
    return v;
  }

 private:
  std::string name_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int lastLine_ = 0;
};

// "type: 2 K": the widget kind K (0 solid, 1 peak, 2 gauss, 3 free).
WidgetKind parseNodeType(TokenReader& in) {
  in.expect("type:", "'type:'");
  const int typeLine = in.line();
  const double marker = in.number("the type's first number");
  const double kind = in.number("the widget kind");
  if (marker != 2.0)
    in.fail("unsupported node type '" + shortest(marker) + " " + shortest(kind) + "' (the first number must be 2)", typeLine);
  if (kind != 0.0 && kind != 1.0 && kind != 2.0 && kind != 3.0)
    in.fail("unknown widget kind " + shortest(kind) + " (0 solid, 1 peak, 2 gauss, 3 free)", typeLine);
  return static_cast<WidgetKind>(static_cast<int>(kind));
}

// "color: ..." 4 components 0..255 (a free widget: 4 or 16, one RGBA a vertex) into wd.rgba.
void parseNodeColour(TokenReader& in, Widget& wd) {
  in.expect("color:", "'color:'");
  const int colourLine = in.line();
  std::vector<double> c;
  while (!in.atEnd() && !in.peekIs("position:")) {
    const int l = in.line();
    const double v = in.number("a colour component");
    if (v < 0.0 || v > 255.0) in.fail("colour component " + shortest(v) + " is outside 0..255", l);
    c.push_back(v / 255.0);
  }
  const std::size_t want = wd.kind == WidgetKind::Free ? 16 : 4;
  if (c.size() != 4 && c.size() != want)
    in.fail(std::string("expected ") + (want == 16 ? "4 or 16" : "4") + " colour components for this node, got " +
                std::to_string(c.size()),
            colourLine);
  for (int v = 0; v < 4; ++v)
    for (int k = 0; k < 4; ++k) wd.rgba[v][k] = c.size() == 16 ? c[v * 4 + k] : c[k];
}

// "position: X Y W H", the size positive.
void parseNodePosition(TokenReader& in, Widget& wd) {
  in.expect("position:", "'position:'");
  const int posLine = in.line();
  wd.x = in.number("X");
  wd.y = in.number("Y");
  wd.w = in.number("W");
  wd.h = in.number("H");
  if (!(wd.w > 0) || !(wd.h > 0))
    in.fail("the node's size " + shortest(wd.w) + " x " + shortest(wd.h) + " is not positive", posLine);
}

// One "node: type: ... color: ... position: ..." after its "node:".
Widget parseNode(TokenReader& in) {
  Widget wd;
  wd.kind = parseNodeType(in);
  parseNodeColour(in, wd);
  parseNodePosition(in, wd);
  return wd;
}

}  // namespace

TransferFunction2D parseTransferFunction2D(const std::string& text, const std::string& nameForErrors) {
  TokenReader in(text, nameForErrors);
  for (const char* h : {"transfer", "function", "definition.2D", ":"}) {
    if (!in.peekIs(h)) in.failHere("expected the header 'transfer function definition.2D :'");
    in.skip();
  }
  TransferFunction2D tf;
  while (!in.atEnd()) {
    if (in.peekIs("end")) {
      in.skip();
      in.expect("TFD", "'end TFD'");
      if (!in.atEnd()) in.failHere("unexpected '" + in.peek().text + "' after 'end TFD'");
      return tf;
    }
    if (!in.peekIs("node:")) in.failHere("expected 'node:' or 'end TFD', got '" + in.peek().text + "'");
    in.skip();
    tf.widgets.push_back(parseNode(in));
  }
  in.failHere("missing 'end TFD'");
}

TransferFunction2D readTransferFunction2D(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  return parseTransferFunction2D(s.str(), path);
}

std::string formatTransferFunction2D(const TransferFunction2D& tf) {
  std::string out = "transfer function definition.2D :\n\n";
  for (const Widget& wd : tf.widgets) {
    out += "node: type: 2 " + std::to_string(static_cast<int>(wd.kind)) + " color:";
    const int vertices = wd.kind == WidgetKind::Free ? 4 : 1;
    for (int v = 0; v < vertices; ++v)
      for (int k = 0; k < 4; ++k) out += " " + formatColour(wd.rgba[v][k]);
    out += "\n    position: " + formatPosition(wd.x) + " " + formatPosition(wd.y) + " " + formatPosition(wd.w) + " " +
           formatPosition(wd.h) + "\n";
  }
  out += "\nend TFD\n";
  return out;
}

void writeTransferFunction2D(const std::string& path, const TransferFunction2D& tf) {
  writeFileAtomically(path, formatTransferFunction2D(tf));
}

TransferFunction2D loadTransferFunction2D(const std::string& path, double vmin, double vmax) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  const std::string text = s.str();
  std::istringstream words(text);
  std::string first;
  words >> first;
  if (first == "ctvdb-tf1d") return fromTransferFunction1D(parseTransferFunction1D(text, path), vmin, vmax);
  return parseTransferFunction2D(text, path);
}

}  // namespace ctvdb::io
