// The 2D transfer function (thesis §3.1, Appendix A.3-A.4): widgets on a 256 x 256 canvas over
// the 2D histogram (first axis: the density bin; second axis: the gradient-magnitude bin, or the
// LH / feature-size axis in those modes), and its 256 x 256 lookup table. Pure C++ (no GL, no
// ImGui).
//
// Canvas coordinates: x = 0..256 along the first axis (bin i covers [i, i+1)); y = 0..256 measured
// from the TOP, as the thesis's Qt canvas and Listing 3.1 do, so gradient bin (row) r covers
// canvas y in (255 - r, 256 - r] and its centre is y = 255.5 - r. A widget covers the half-open
// box [x, x+w) x [y, y+h) and nothing outside it.
//
// Widgets (A.4):
//   Solid: one colour, constant alpha.
//   Peak:  one colour; alpha a linear ramp in x, 0 at both vertical edges, the colour's alpha at
//          the middle: alpha = a * (1 - |2u - 1|), u = (px - x) / w.
//   Gauss: one colour; alpha = a * exp(-kGaussK * ((dx / (w/2))^2 + (dy / (h/2))^2)), dx, dy from
//          the box centre; kGaussK = 2, so alpha is a * e^-2 (13.5 %) at the middle of each edge
//          (the thesis gives no constant). Zero outside the box.
//   Free:  a colour per vertex, rgba[0] = upper-left, [1] = upper-right, [2] = lower-right,
//          [3] = lower-left (clockwise from the upper left); bilinear in straight (not
//          premultiplied) rgba, first along x on the top and bottom edges, then along y.
// Colour components are in [0,1]; alpha is the opacity of one voxel-length sample, as in 1D.
//
// The lookup table (eq. 3.1): entry gBin * 256 + dBin, evaluated at the bin centre
// (px, py) = (dBin + 0.5, 255.5 - gBin). The widgets are composited back to front, the first
// widget (bottom of the list) farthest back: with premultiplied colours c_i = (a_i rgb_i, a_i),
//   acc = 0;  for i = 0 .. n-1: acc = c_i + (1 - a_i) acc         (C'_i = C_i + (1 - A_i) C'_{i+1})
// so a later widget is on top. The stored entry is STRAIGHT (un-premultiplied, like the 1D LUT):
// rgb = acc.rgb / acc.a, alpha = acc.a; where acc.a == 0 the rgb is the straight colour of the
// topmost widget covering the point (0 where none does), so a converted 1D TF's transparent
// entries keep the 1D colour. The LUT is meant for a linear lookup with texel centres at the bin
// centres (texture coordinate = normalized density, normalized gradient magnitude).
//
// The .tf2d format (Listing 3.1, read verbatim; whitespace and line breaks between tokens are free):
//   transfer function definition.2D :
//   node: type: 2 K color: R G B A [R G B A x3 more for K = 3]
//       position: X Y W H
//   ...
//   end TFD
// Our reading of "type: 2 K": the first number is a format / dimension marker (always 2; other
// values are rejected), the second the widget kind in A.4's order: 0 = solid, 1 = peak,
// 2 = gauss, 3 = free. The listing bears this out: its "2 3" node has four colours (the free
// widget), its "2 1" nodes one. Colours are 0..255 (decimals accepted; written as integers when
// they are whole multiples of 1/255, otherwise with the shortest exact decimal). A free node may
// also give a single colour for all four vertices. Nodes are in list order, bottom first.
// X Y is the upper-left vertex of the bounding box, W H its size (> 0), in canvas units.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "io/transfer_function_1d.h"

namespace ctvdb::io {

enum class WidgetKind { Solid = 0, Peak = 1, Gauss = 2, Free = 3 };

inline constexpr double kGaussK = 2.0;
inline constexpr int kTf2dSize = 256;

struct Widget {
  WidgetKind kind = WidgetKind::Solid;
  double x = 0, y = 0, w = 0, h = 0;  // bounding box, canvas units, y from the top
  // rgba[0] is the colour of Solid, Peak and Gauss (rgba[1..3] ignored, kept equal to it);
  // Free: upper-left, upper-right, lower-right, lower-left.
  std::array<std::array<double, 4>, 4> rgba{};

  bool contains(double px, double py) const { return px >= x && px < x + w && py >= y && py < y + h; }
  // Straight rgba at canvas point (px, py); {0,0,0,0} outside the box.
  std::array<double, 4> evaluate(double px, double py) const;

  static Widget make(WidgetKind kind, double x, double y, double w, double h, const std::array<double, 4>& rgba);
  bool operator==(const Widget& o) const {
    return kind == o.kind && x == o.x && y == o.y && w == o.w && h == o.h && rgba == o.rgba;
  }
};

struct TransferFunction2D {
  std::vector<Widget> widgets;  // bottom first: later widgets are on top

  // Straight rgba at a canvas point, composited as described above.
  std::array<double, 4> evaluate(double px, double py) const;
  // 256 x 256 entries, index gBin * 256 + dBin, straight rgba.
  std::vector<std::array<float, 4>> lookupTable() const;
  bool operator==(const TransferFunction2D& o) const { return widgets == o.widgets; }
};

// Snapping (A.4), for a drag that moves widget `index`: the widget is translated so that its
// nearest snap line lies on another widget's snap line, separately in x and y, when the distance
// is at most `tolerance` and the two boxes (grown by the tolerance) touch. Snap lines: Solid and
// Free: all four edges; Peak: its top and bottom edges and, vertically, its middle x + w/2 (where
// the alpha ramps meet) instead of its left and right edges; Gauss: none (it never snaps and
// nothing snaps to it). Holding Shift (no snapping) is the caller's business: don't call this.
// Returns the function with the widget moved; throws std::out_of_range for a bad index.
TransferFunction2D snapWidget(const TransferFunction2D& tf, int index, double tolerance);

// "Convert 1D TF" (A.3): exact for the GM and feature-size modes. One Free widget per segment
// between consecutive control points (its left vertices the left point's colour, its right
// vertices the right point's), spanning the whole second axis, plus constant widgets before the
// first and after the last point. Every LUT row then equals tf.evaluate((dBin + 0.5) / 256, vmin,
// vmax), the 1D function at the density bin centres. vmin/vmax: the scan's value range.
TransferFunction2D fromTransferFunction1D(const TransferFunction1D& tf, double vmin, double vmax);

// Throws InputError(path, "line N: ...") on a broken file.
TransferFunction2D parseTransferFunction2D(const std::string& text, const std::string& nameForErrors);
TransferFunction2D readTransferFunction2D(const std::string& path);
std::string formatTransferFunction2D(const TransferFunction2D& tf);
void writeTransferFunction2D(const std::string& path, const TransferFunction2D& tf);  // atomic

// A .tf2d file, or a .tf1d file (by its "ctvdb-tf1d" header) converted with fromTransferFunction1D.
TransferFunction2D loadTransferFunction2D(const std::string& path, double vmin, double vmax);

}  // namespace ctvdb::io
