// The 2D TF canvas's input other than the mouse: the wheel (alpha of the last used widget),
// colour requests and edits per vertex, and the keys of the Appendix A.5 table
// (ui/panel/tf2d_canvas.h).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "ui/panel/tf2d_canvas.h"

namespace ctvdb::panel {

using io::Widget;
using io::WidgetKind;

// ---- wheel, colour ----

bool Tf2dCanvas::wheel(double steps) {
  if (selected_ < 0 || selected_ >= static_cast<int>(tf_.widgets.size())) return false;
  Widget& w = tf_.widgets[static_cast<std::size_t>(selected_)];
  const auto before = w.rgba;
  for (auto& c : w.rgba) c[3] = std::clamp(c[3] + steps * kWheelAlphaStep, 0.0, 1.0);
  if (w.rgba != before) changed();
  return true;
}

std::optional<ColourRequest> Tf2dCanvas::takeColourRequest() {
  auto r = colourRequest_;
  colourRequest_.reset();
  return r;
}

void Tf2dCanvas::setColour(int widget, unsigned vertexMask, const std::array<double, 4>& rgba) {
  if (widget < 0 || widget >= static_cast<int>(tf_.widgets.size()))
    throw std::out_of_range("Tf2dCanvas::setColour: no widget " + std::to_string(widget));
  std::array<double, 4> c;
  for (int k = 0; k < 4; ++k) c[static_cast<std::size_t>(k)] = std::clamp(rgba[static_cast<std::size_t>(k)], 0.0, 1.0);
  Widget& w = tf_.widgets[static_cast<std::size_t>(widget)];
  const auto before = w.rgba;
  if (w.kind != WidgetKind::Free) vertexMask = 0xF;
  for (int v = 0; v < 4; ++v)
    if (vertexMask & (1u << v)) w.rgba[static_cast<std::size_t>(v)] = c;
  selected_ = widget;
  if (w.rgba != before) changed();
}

bool Tf2dCanvas::setColour(const std::array<double, 4>& rgba) {
  const int n = static_cast<int>(tf_.widgets.size());
  if (colourTarget_.widget >= 0 && colourTarget_.widget < n) {
    setColour(colourTarget_.widget, colourTarget_.vertexMask, rgba);
    return true;
  }
  if (selected_ >= 0 && selected_ < n) {
    setColour(selected_, 0xF, rgba);
    return true;
  }
  return false;
}

// ---- keys ----

KeyResult Tf2dCanvas::key(Key key, Mods mods) {
  KeyResult r;
  r.action = dispatch(key, mods);
  r.handled = true;
  const Point centre{view_.x0 + 0.5 * view_.size, view_.y0 + 0.5 * view_.size};
  const double step = kNudge * view_.scale();
  switch (r.action) {
    case Action::ToolSolid: tool_ = WidgetKind::Solid; break;
    case Action::ToolPeak: tool_ = WidgetKind::Peak; break;
    case Action::ToolGauss: tool_ = WidgetKind::Gauss; break;
    case Action::ToolFree: tool_ = WidgetKind::Free; break;
    case Action::ClearTf2d: clear(); break;
    case Action::ToggleHelpLines: helpLines_ = !helpLines_; break;
    case Action::ZoomIn: view_.zoomAbout(centre, kZoomStep); break;
    case Action::ZoomOut: view_.zoomAbout(centre, 1.0 / kZoomStep); break;
    case Action::ZoomReset: view_.reset(); break;
    case Action::DeleteSelected:
      if (selected_ >= 0) removeWidget(selected_);
      break;
    case Action::BringToFront:
      if (selected_ >= 0) bringToFront(selected_);
      break;
    case Action::SendToBack:
      if (selected_ >= 0) sendToBack(selected_);
      break;
    case Action::NudgeLeft: nudge(-step, 0); break;
    case Action::NudgeRight: nudge(step, 0); break;
    case Action::NudgeUp: nudge(0, -step); break;  // y grows downwards
    case Action::NudgeDown: nudge(0, step); break;
    case Action::CancelDrag: cancelDrag(); break;
    default: r.handled = false; break;
  }
  return r;
}

}  // namespace ctvdb::panel
