#include "ui/panel/tf1d_editor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ctvdb::panel {
namespace {

io::TransferFunction1D normalized(const io::TransferFunction1D& tf, double vmin, double vmax) {
  io::TransferFunction1D out = tf;
  if (tf.space == io::TransferFunction1D::Space::Values && vmax > vmin) {
    for (auto& p : out.points) p.x = (p.x - vmin) / (vmax - vmin);
    out.space = io::TransferFunction1D::Space::Normalized;
  }
  std::stable_sort(out.points.begin(), out.points.end(),
                   [](const io::ControlPoint& a, const io::ControlPoint& b) { return a.x < b.x; });
  return out;
}

}  // namespace

Tf1dEditor::Tf1dEditor(io::TransferFunction1D tf, double vmin, double vmax) { setTransferFunction(tf, vmin, vmax); }

void Tf1dEditor::setTransferFunction(const io::TransferFunction1D& tf, double vmin, double vmax) {
  vmin_ = vmin;
  vmax_ = vmax;
  tf_ = normalized(tf, vmin, vmax);
  selected_ = drag_ = -1;
  colourRequest_.reset();
  changed();
}

int Tf1dEditor::hitTest(const Point& p) const {
  int best = -1;
  double bestD = 0;
  for (int i = 0; i < static_cast<int>(tf_.points.size()); ++i) {
    const auto& c = tf_.points[static_cast<std::size_t>(i)];
    const double dt = std::abs(c.x - p.x), da = std::abs(c.rgba[3] - p.y);
    if (dt > kHitT || da > kHitAlpha) continue;
    const double d = std::hypot(dt / kHitT, da / kHitAlpha);
    if (best < 0 || d <= bestD) {
      best = i;
      bestD = d;
    }
  }
  return best;
}

void Tf1dEditor::mouseDown(const Point& p, MouseButton button) {
  if (drag_ >= 0) return;
  const int hit = hitTest(p);
  if (button == MouseButton::Right) {
    if (hit >= 0) removePoint(hit);
    return;
  }
  if (button != MouseButton::Left) return;
  press_ = p;
  moved_ = false;
  added_ = false;
  if (hit >= 0) {
    drag_ = hit;
  } else {
    const double t = std::clamp(p.x, 0.0, 1.0);
    std::array<double, 4> c{1, 1, 1, 1};
    if (!tf_.points.empty()) c = tf_.evaluate(t, 0.0, 1.0);
    c[3] = std::clamp(p.y, 0.0, 1.0);
    drag_ = addPoint(t, c);
    added_ = true;
  }
  selected_ = drag_;
  const auto& c = tf_.points[static_cast<std::size_t>(drag_)];
  start_ = {c.x, c.rgba[3]};
}

void Tf1dEditor::mouseMove(const Point& p) {
  if (drag_ < 0) return;
  if (!moved_ && std::max(std::abs(p.x - press_.x), std::abs(p.y - press_.y)) <= kClickSlop) return;
  moved_ = true;
  movePoint(drag_, start_.x + (p.x - press_.x), start_.y + (p.y - press_.y));
}

void Tf1dEditor::mouseUp(const Point& p) {
  if (drag_ < 0) return;
  mouseMove(p);
  if (!moved_ && !added_) colourRequest_ = drag_;
  drag_ = -1;
}

std::optional<int> Tf1dEditor::takeColourRequest() {
  auto r = colourRequest_;
  colourRequest_.reset();
  return r;
}

void Tf1dEditor::setColour(int point, const std::array<double, 4>& rgba) {
  if (point < 0 || point >= static_cast<int>(tf_.points.size()))
    throw std::out_of_range("Tf1dEditor::setColour: no point " + std::to_string(point));
  auto& c = tf_.points[static_cast<std::size_t>(point)].rgba;
  const auto before = c;
  for (int k = 0; k < 4; ++k) c[static_cast<std::size_t>(k)] = std::clamp(rgba[static_cast<std::size_t>(k)], 0.0, 1.0);
  selected_ = point;
  if (c != before) changed();
}

int Tf1dEditor::addPoint(double t, const std::array<double, 4>& rgba) {
  io::ControlPoint cp;
  cp.x = std::clamp(t, 0.0, 1.0);
  for (int k = 0; k < 4; ++k) cp.rgba[static_cast<std::size_t>(k)] = std::clamp(rgba[static_cast<std::size_t>(k)], 0.0, 1.0);
  // After any points at the same t, so it is the one that wins at a step.
  const auto it = std::upper_bound(tf_.points.begin(), tf_.points.end(), cp.x,
                                   [](double x, const io::ControlPoint& q) { return x < q.x; });
  const int index = static_cast<int>(it - tf_.points.begin());
  tf_.points.insert(it, cp);
  selected_ = index;
  changed();
  return index;
}

void Tf1dEditor::removePoint(int point) {
  if (point < 0 || point >= static_cast<int>(tf_.points.size()))
    throw std::out_of_range("Tf1dEditor::removePoint: no point " + std::to_string(point));
  tf_.points.erase(tf_.points.begin() + point);
  if (selected_ == point) selected_ = -1;
  else if (selected_ > point) --selected_;
  drag_ = -1;
  colourRequest_.reset();
  changed();
}

void Tf1dEditor::movePoint(int point, double t, double alpha) {
  const int n = static_cast<int>(tf_.points.size());
  if (point < 0 || point >= n) throw std::out_of_range("Tf1dEditor::movePoint: no point " + std::to_string(point));
  const double lo = point > 0 ? tf_.points[static_cast<std::size_t>(point - 1)].x : 0.0;
  const double hi = point + 1 < n ? tf_.points[static_cast<std::size_t>(point + 1)].x : 1.0;
  auto& c = tf_.points[static_cast<std::size_t>(point)];
  const io::ControlPoint before = c;
  c.x = std::clamp(t, std::max(0.0, lo), std::min(1.0, hi));
  c.rgba[3] = std::clamp(alpha, 0.0, 1.0);
  selected_ = point;
  if (c.x != before.x || c.rgba != before.rgba) changed();
}

void Tf1dEditor::applyPreset(const std::string& name) {
  setTransferFunction(io::transferFunctionPreset(name), vmin_, vmax_);
}

void Tf1dEditor::load(const std::string& path) { setTransferFunction(io::readTransferFunction1D(path), vmin_, vmax_); }

void Tf1dEditor::save(const std::string& path) const { io::writeTransferFunction1D(path, tf_); }

}  // namespace ctvdb::panel
