// The 1D transfer-function panel as a model: control points of an io::TransferFunction1D edited
// over the density histogram (drawn log scale, histogram_view.h). No ImGui, no GL.
//
// Coordinates: x = t, the normalized density in [0,1] of the scan's value range (left to right);
// y = alpha in [0,1], UP (0 at the bottom of the panel, 1 at the top). The app maps a mouse position
// (fractions u right, v down of the panel) to (t, alpha) = (u, 1 - v).
//
// The editor always holds the function in Space::Normalized: a Space::Values function (a .tf1d
// with "space values") is converted with the scan's value range when it is set or loaded, and saved
// normalized.
//
// Mouse:
//   left press on a point (|dt| <= kHitT and |dalpha| <= kHitAlpha; the nearest one wins, then the
//   later one): a drag moves it by the mouse's movement since the press, t clamped between its neighbours' t (points never swap) and to
//   [0,1], alpha to [0,1]; press and release without moving (kClickSlop) posts a colour request;
//   left press elsewhere: adds a point at (t, alpha) with the function's colour at t (white on an
//   empty function), selects it, and a drag that follows moves it;
//   right press on a point: removes it.
// Selection: the last point added, clicked or dragged; -1 for none.
// version(): incremented on every change of tf().
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/transfer_function_1d.h"
#include "ui/panel/tf2d_canvas.h"  // Point, MouseButton

namespace ctvdb::panel {

class Tf1dEditor {
 public:
  static constexpr double kHitT = 0.012;      // about 3 bins
  static constexpr double kHitAlpha = 0.04;
  static constexpr double kClickSlop = 0.002;

  Tf1dEditor() = default;
  // Value range of the scan (for Space::Values files); vmin < vmax, or the function is taken as is.
  Tf1dEditor(io::TransferFunction1D tf, double vmin, double vmax);

  const io::TransferFunction1D& tf() const { return tf_; }
  void setTransferFunction(const io::TransferFunction1D& tf, double vmin, double vmax);
  std::uint64_t version() const { return version_; }
  int selected() const { return selected_; }

  // Index of the point under (t, alpha), -1 if none.
  int hitTest(const Point& p) const;
  void mouseDown(const Point& p, MouseButton button);
  void mouseMove(const Point& p);
  void mouseUp(const Point& p);
  bool dragging() const { return drag_ >= 0; }

  // The point the last click asked a colour for, once.
  std::optional<int> takeColourRequest();
  // Sets a point's rgba (all four components, clamped to [0,1]). std::out_of_range on a bad index.
  void setColour(int point, const std::array<double, 4>& rgba);

  int addPoint(double t, const std::array<double, 4>& rgba);  // kept sorted; returns its index
  void removePoint(int point);
  void movePoint(int point, double t, double alpha);  // with the drag's clamping

  // io presets (io::transferFunctionPresetNames); std::invalid_argument for an unknown name.
  void applyPreset(const std::string& name);
  // .tf1d files; load leaves everything unchanged on a broken file (io::InputError).
  void load(const std::string& path);
  void save(const std::string& path) const;

  // The 256-entry table the raycaster uses (io::TransferFunction1D::lookupTable).
  std::vector<std::array<float, 4>> lookupTable() const { return tf_.lookupTable(0.0, 1.0); }

 private:
  void changed() { ++version_; }
  io::TransferFunction1D tf_;
  double vmin_ = 0.0, vmax_ = 1.0;
  int selected_ = -1;
  int drag_ = -1;
  bool moved_ = false, added_ = false;
  Point press_, start_;  // the press, and the dragged point's (t, alpha) then
  std::optional<int> colourRequest_;
  std::uint64_t version_ = 0;
};

}  // namespace ctvdb::panel
