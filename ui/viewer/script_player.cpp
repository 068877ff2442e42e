#include "ui/viewer/script_player.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cfloat>

#include "ui/viewer/key_map.h"

namespace ctvdb::viewer {
namespace {

int buttonIndex(panel::MouseButton b) {
  switch (b) {
    case panel::MouseButton::Left: return 0;
    case panel::MouseButton::Right: return 1;
    case panel::MouseButton::Middle: return 2;
  }
  return 0;
}

}  // namespace

ScriptPlayer::ScriptPlayer(std::vector<panel::ScriptEvent> events, Host host)
    : events_(std::move(events)), host_(std::move(host)) {}

bool ScriptPlayer::toWindow(const panel::ScriptEvent& e, double x, double y, float* wx, float* wy) {
  using T = panel::ScriptTarget;
  if (e.target == T::Window) {
    *wx = static_cast<float>(x);
    *wy = static_cast<float>(y);
    return true;
  }
  const std::string where = "script line " + std::to_string(e.line) + ": ";
  if (e.target == T::Axial || e.target == T::Coronal || e.target == T::Sagittal) {
    if (host_.slicePoint && host_.slicePoint(e.target, x, y, wx, wy)) return true;
    host_.error(where + "the " + std::string(panel::toString(e.target)) + " view is not on screen");
    return false;
  }
  const ScreenRect r = host_.rect(e.target);
  if (!r.valid()) {
    host_.error(where + "the " + std::string(panel::toString(e.target)) + " panel is not on screen");
    return false;
  }
  double u = x, v = y;  // fractions of the rectangle
  if (e.target == T::Tf2d) {
    const panel::CanvasView view = host_.canvasView();
    if (!view.visible({x, y})) {
      host_.error(where + "canvas point outside the zoomed view");
      return false;
    }
    const auto f = view.toFraction({x, y});
    u = f[0];
    v = f[1];
  } else if (e.target == T::Tf1d) {
    v = 1.0 - y;  // alpha up
  }
  *wx = r.x + static_cast<float>(u) * r.w;
  *wy = r.y + static_cast<float>(v) * r.h;
  return true;
}

// The step that moves the cursor to window pixel (x, y).
ScriptPlayer::Step ScriptPlayer::moveStep(float x, float y) {
  Step s;
  s.move = true;
  s.x = x;
  s.y = y;
  return s;
}

// `at` (a cursor move) with button b pressed (down) or released.
ScriptPlayer::Step ScriptPlayer::buttonStep(Step at, int b, bool down) {
  at.button = b;
  at.down = down;
  return at;
}

// Appends s with the event's modifiers held.
void ScriptPlayer::pushWithMods(const panel::ScriptEvent& e, Step s) {
  s.mods = e.mods;
  s.setMods = true;
  steps_.push_back(s);
}

void ScriptPlayer::expand(const panel::ScriptEvent& e) {
  using K = panel::ScriptEvent::Kind;
  switch (e.kind) {
    case K::Wait: {
      Step s;
      s.wait = e.frames;
      steps_.push_back(s);
      return;
    }
    case K::Ui: {
      Step s;
      s.ui = &e;
      steps_.push_back(s);
      return;
    }
    case K::Key: return expandKey(e);
    case K::Wheel: return expandWheel(e);
    case K::Move: {
      float x = 0, y = 0;
      if (toWindow(e, e.x, e.y, &x, &y)) pushWithMods(e, moveStep(x, y));
      return;
    }
    case K::Down:
    case K::Up:
    case K::Click: return expandPress(e);
    case K::Drag: return expandDrag(e);
  }
}

// A key press and release with the event's modifiers, then the modifiers up.
void ScriptPlayer::expandKey(const panel::ScriptEvent& e) {
  const auto codes = glfwKeysOf(e.key);
  if (codes.empty()) {
    host_.error("script line " + std::to_string(e.line) + ": key cannot be pressed");
    return;
  }
  Step press;
  press.key = codes[0];
  press.down = true;
  pushWithMods(e, press);
  Step release = press;
  release.down = false;
  pushWithMods(e, release);
  steps_.push_back(Step{});  // modifiers up
}

// A wheel turn, over the event's point unless it targets the whole window.
void ScriptPlayer::expandWheel(const panel::ScriptEvent& e) {
  if (e.target != panel::ScriptTarget::Window) {
    float x = 0, y = 0;
    if (!toWindow(e, e.x, e.y, &x, &y)) return;
    pushWithMods(e, moveStep(x, y));
  }
  Step w;
  w.wheel = static_cast<float>(e.wheel);
  pushWithMods(e, w);
  steps_.push_back(Step{});
}

// down: press there; up: release there; click: move there, press, release. The modifiers go
// up after a release.
void ScriptPlayer::expandPress(const panel::ScriptEvent& e) {
  using K = panel::ScriptEvent::Kind;
  float x = 0, y = 0;
  if (!toWindow(e, e.x, e.y, &x, &y)) return;
  const Step at = moveStep(x, y);
  const int b = buttonIndex(e.button);
  if (e.kind == K::Click) pushWithMods(e, at);
  if (e.kind != K::Up) pushWithMods(e, buttonStep(at, b, true));
  if (e.kind != K::Down) {
    pushWithMods(e, buttonStep(at, b, false));
    steps_.push_back(Step{});
  }
}

// Press at the start, e.steps cursor moves along the line to the end, release there.
void ScriptPlayer::expandDrag(const panel::ScriptEvent& e) {
  float x0 = 0, y0 = 0;
  if (!toWindow(e, e.x, e.y, &x0, &y0)) return;
  std::vector<Step> path;
  const int n = std::max(1, e.steps);
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double px = i == n ? e.x1 : e.x + (e.x1 - e.x) * t, py = i == n ? e.y1 : e.y + (e.y1 - e.y) * t;
    // Intermediate points map like the ends; outside a zoomed canvas they are clamped by
    // mapping through the panel rectangle linearly instead.
    float wx = 0, wy = 0;
    if (!toWindow(e, px, py, &wx, &wy)) return;
    path.push_back(moveStep(wx, wy));
  }
  const int b = buttonIndex(e.button);
  const Step start = moveStep(x0, y0);
  pushWithMods(e, start);
  pushWithMods(e, buttonStep(start, b, true));
  for (const Step& s : path) pushWithMods(e, s);
  pushWithMods(e, buttonStep(path.back(), b, false));
  steps_.push_back(Step{});
}

void ScriptPlayer::apply() {
  ImGuiIO& io = ImGui::GetIO();
  if (!started_) {
    if (host_.ready && !host_.ready()) return;
    started_ = true;
  }
  if (wait_ > 0) {
    --wait_;
  } else {
    while (steps_.empty() && next_ < events_.size()) expand(events_[next_++]);
    if (!steps_.empty()) {
      active_ = true;
      const Step s = steps_.front();
      steps_.pop_front();
      if (s.wait > 0) wait_ = s.wait - 1;
      if (s.move) {
        x_ = s.x;
        y_ = s.y;
      }
      mods_ = s.setMods ? s.mods : panel::kNoMods;
      if (s.button >= 0) buttons_[s.button] = s.down;
      if (s.key >= 0) {
        if (s.down) keys_.insert(s.key);
        else keys_.erase(s.key);
        io.KeysDown[s.key] = s.down;
      }
      if (s.wheel != 0) io.MouseWheel += s.wheel;
      if (s.ui && !host_.ui(s.ui->command, s.ui->args)) steps_.push_front(s);
    }
  }
  if (!active_) return;
  // The state the script holds, over whatever the (absent) real devices said.
  io.MousePos = x_ >= 0 ? ImVec2(x_, y_) : ImVec2(-FLT_MAX, -FLT_MAX);
  for (int i = 0; i < 3; ++i) io.MouseDown[i] = buttons_[i];
  for (int k : keys_) io.KeysDown[k] = true;
  io.KeyShift = (mods_ & panel::kShift) != 0;
  io.KeyCtrl = (mods_ & panel::kCtrl) != 0;
  io.KeyAlt = (mods_ & panel::kAlt) != 0;
  io.KeysDown[GLFW_KEY_LEFT_SHIFT] = io.KeyShift;
  io.KeysDown[GLFW_KEY_LEFT_CONTROL] = io.KeyCtrl;
  io.KeysDown[GLFW_KEY_LEFT_ALT] = io.KeyAlt;
}

}  // namespace ctvdb::viewer
