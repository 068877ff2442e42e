#include "io/transfer_function_1d.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

// x of a point mapped to a normalized density.
double normalizedX(const TransferFunction1D& tf, double x, double vmin, double vmax) {
  if (tf.space == TransferFunction1D::Space::Normalized) return x;
  const double range = vmax - vmin;
  if (!(range > 0)) return x <= vmin ? 0.0 : 1.0;  // a constant scan: every voxel is at t = 0
  return (x - vmin) / range;
}

std::string formatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool parseDouble(const std::string& s, double* out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e;
}

}  // namespace

std::array<double, 4> TransferFunction1D::evaluate(double t, double vmin, double vmax) const {
  if (points.empty()) return {0, 0, 0, 0};
  const double x0 = normalizedX(*this, points.front().x, vmin, vmax);
  if (!(t > x0)) return points.front().rgba;  // also NaN
  const double xn = normalizedX(*this, points.back().x, vmin, vmax);
  if (t >= xn) return points.back().rgba;
  // The first point with x > t; its predecessor has x <= t.
  std::size_t hi = 1;
  while (hi < points.size() && normalizedX(*this, points[hi].x, vmin, vmax) <= t) ++hi;
  const ControlPoint& a = points[hi - 1];
  const ControlPoint& b = points[hi];
  const double xa = normalizedX(*this, a.x, vmin, vmax), xb = normalizedX(*this, b.x, vmin, vmax);
  const double dx = xb - xa;
  const double f = dx > 0 ? (t - xa) / dx : 1.0;
  std::array<double, 4> out;
  for (int c = 0; c < 4; ++c) out[c] = a.rgba[c] + f * (b.rgba[c] - a.rgba[c]);
  return out;
}

std::vector<std::array<float, 4>> TransferFunction1D::lookupTable(double vmin, double vmax, int size) const {
  if (size < 1) throw std::invalid_argument("lookup table size must be positive");
  std::vector<std::array<float, 4>> lut(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i) {
    const double t = size == 1 ? 0.0 : static_cast<double>(i) / (size - 1);
    const auto c = evaluate(t, vmin, vmax);
    for (int k = 0; k < 4; ++k) lut[i][k] = static_cast<float>(c[k]);
  }
  return lut;
}

TransferFunction1D parseTransferFunction1D(const std::string& text, const std::string& nameForErrors) {
  TransferFunction1D tf;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool header = false, space = false;
  auto fail = [&](const std::string& what) {
    throw InputError(nameForErrors, "line " + std::to_string(lineNo) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    if (!header) {
      if (w[0] != "ctvdb-tf1d") fail("expected the header 'ctvdb-tf1d 1'");
      if (w.size() != 2) fail("expected the header 'ctvdb-tf1d 1'");
      if (w[1] != "1") fail("unsupported version '" + w[1] + "' (this reader knows version 1)");
      header = true;
      continue;
    }
    if (w[0] == "space") {
      if (w.size() != 2) fail("expected 'space normalized' or 'space values'");
      if (space) fail("'space' given twice");
      if (!tf.points.empty()) fail("'space' must come before the points");
      if (w[1] == "normalized") tf.space = TransferFunction1D::Space::Normalized;
      else if (w[1] == "values") tf.space = TransferFunction1D::Space::Values;
      else fail("unknown space '" + w[1] + "' (expected normalized or values)");
      space = true;
    } else if (w[0] == "point") {
      if (w.size() != 6) fail("expected 'point X R G B A' (5 numbers), got " + std::to_string(w.size() - 1));
      double v[5];
      static const char* names[5] = {"X", "R", "G", "B", "A"};
      for (int i = 0; i < 5; ++i) {
        if (!parseDouble(w[i + 1], &v[i])) fail(std::string("bad number for ") + names[i] + ": '" + w[i + 1] + "'");
        if (!std::isfinite(v[i])) fail(std::string(names[i]) + " is not finite: '" + w[i + 1] + "'");
        if (i > 0 && (v[i] < 0.0 || v[i] > 1.0))
          fail(std::string(names[i]) + " = " + w[i + 1] + " is outside [0,1]");
      }
      ControlPoint p;
      p.x = v[0];
      p.rgba = {v[1], v[2], v[3], v[4]};
      tf.points.push_back(p);
    } else {
      fail("unknown keyword '" + w[0] + "' (expected space or point)");
    }
  }
  if (lineNo == 0) lineNo = 1;
  if (!header) fail("expected the header 'ctvdb-tf1d 1' (empty file)");
  if (tf.points.empty()) fail("no control points (at least one 'point X R G B A' is needed)");
  std::stable_sort(tf.points.begin(), tf.points.end(),
                   [](const ControlPoint& a, const ControlPoint& b) { return a.x < b.x; });
  return tf;
}

TransferFunction1D readTransferFunction1D(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  return parseTransferFunction1D(s.str(), path);
}

std::string formatTransferFunction1D(const TransferFunction1D& tf) {
  std::string out = "ctvdb-tf1d 1\n";
  out += tf.space == TransferFunction1D::Space::Values ? "space values\n" : "space normalized\n";
  for (const ControlPoint& p : tf.points) {
    out += "point " + formatDouble(p.x);
    for (double c : p.rgba) out += " " + formatDouble(c);
    out += "\n";
  }
  return out;
}

void writeTransferFunction1D(const std::string& path, const TransferFunction1D& tf) {
  writeFileAtomically(path, formatTransferFunction1D(tf));
}

namespace {
TransferFunction1D makeTf(std::initializer_list<ControlPoint> points) {
  TransferFunction1D tf;
  tf.space = TransferFunction1D::Space::Normalized;
  tf.points = points;
  return tf;
}
}  // namespace

TransferFunction1D transferFunctionPreset(const std::string& name) {
  if (name == "part")  // air clear up to 0.3, a ramp to opaque grey material by 0.45
    return makeTf({{0.0, {0.80, 0.80, 0.80, 0.0}},
                   {0.30, {0.80, 0.80, 0.80, 0.0}},
                   {0.45, {0.82, 0.80, 0.76, 1.0}},
                   {1.0, {0.92, 0.90, 0.86, 1.0}}});
  if (name == "part-translucent")  // the same ramp to a low opacity, to look through the part
    return makeTf({{0.0, {0.80, 0.80, 0.80, 0.0}},
                   {0.30, {0.80, 0.80, 0.80, 0.0}},
                   {0.45, {0.85, 0.78, 0.65, 0.04}},
                   {1.0, {0.95, 0.90, 0.80, 0.08}}});
  if (name == "dense")  // only the top ~20 % of the range: steel inserts in a light-metal part
    return makeTf({{0.0, {0.60, 0.70, 0.90, 0.0}},
                   {0.78, {0.60, 0.70, 0.90, 0.0}},
                   {0.86, {0.65, 0.75, 0.95, 1.0}},
                   {1.0, {0.80, 0.85, 1.00, 1.0}}});
  if (name == "pores")  // air-like values opaque red, the material faint
    return makeTf({{0.0, {0.90, 0.10, 0.05, 1.0}},
                   {0.20, {0.90, 0.10, 0.05, 1.0}},
                   {0.32, {0.70, 0.70, 0.70, 0.01}},
                   {1.0, {0.80, 0.80, 0.80, 0.01}}});
  throw std::invalid_argument("unknown transfer function preset '" + name + "' (part, part-translucent, dense, pores)");
}

std::vector<std::string> transferFunctionPresetNames() { return {"part", "part-translucent", "dense", "pores"}; }

}  // namespace ctvdb::io
