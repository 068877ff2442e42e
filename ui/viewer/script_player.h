// Replays a --script (ui/panel/input_script.h) as input: every event becomes one or more input
// steps (cursor moves, button and key presses and releases, wheel turns), one step a frame, written
// into ImGui's IO after the GLFW backend has read the real devices and before ImGui::NewFrame, so
// ImGui and the viewer's handlers see them exactly as real input. (Dear ImGui 1.86, Debian 12's,
// has no input event queue yet - io.AddMousePosEvent and friends came in 1.87 - so the step sets
// io.MousePos, io.MouseDown, io.MouseWheel, io.KeysDown and io.KeyCtrl/Shift/Alt, which is what
// that backend does for real input.) Panel events are mapped to window pixels through the panel's
// last screen rectangle when their first step runs. `ui` commands go to the host.
#pragma once
#include <array>
#include <deque>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "ui/panel/input_script.h"
#include "ui/panel/tf2d_canvas.h"

namespace ctvdb::viewer {

// A panel's last rectangle on screen, window pixels (x right, y down).
struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool valid() const { return w > 0 && h > 0; }
};

class ScriptPlayer {
 public:
  struct Host {
    std::function<ScreenRect(panel::ScriptTarget)> rect;
    std::function<panel::CanvasView()> canvasView;
    // A slice view's voxel (u, v) centre in window pixels; false when the view is not shown.
    std::function<bool(panel::ScriptTarget, double, double, float*, float*)> slicePoint;
    // Runs a `ui` command; false: not yet (e.g. `ui wait-jobs` while a job runs), retried next frame.
    std::function<bool(const std::string&, const std::vector<std::string>&)> ui;
    std::function<void(const std::string&)> error;  // an event that cannot be replayed
    // The script starts once this is true (the panels laid out, the scan loaded or failed), as a
    // user waits for the window before using it.
    std::function<bool()> ready;
  };
  ScriptPlayer(std::vector<panel::ScriptEvent> events, Host host);

  // Once a frame, between ImGui_ImplGlfw_NewFrame and ImGui::NewFrame.
  void apply();
  // Every event has been replayed (and every button and key released).
  bool done() const { return next_ >= events_.size() && steps_.empty() && wait_ == 0; }
  int eventsReplayed() const { return static_cast<int>(next_); }

 private:
  struct Step {
    bool move = false;
    float x = 0, y = 0;
    int button = -1;  // 0 left, 1 right, 2 middle
    bool down = false;
    float wheel = 0;
    int key = -1;  // GLFW key code
    panel::Mods mods = panel::kNoMods;
    bool setMods = false;
    int wait = 0;
    const panel::ScriptEvent* ui = nullptr;
  };
  static Step moveStep(float x, float y);
  static Step buttonStep(Step at, int b, bool down);
  void pushWithMods(const panel::ScriptEvent& e, Step s);
  void expand(const panel::ScriptEvent& e);
  void expandKey(const panel::ScriptEvent& e);
  void expandWheel(const panel::ScriptEvent& e);
  void expandPress(const panel::ScriptEvent& e);
  void expandDrag(const panel::ScriptEvent& e);
  bool toWindow(const panel::ScriptEvent& e, double x, double y, float* wx, float* wy);

  std::vector<panel::ScriptEvent> events_;
  Host host_;
  std::size_t next_ = 0;
  std::deque<Step> steps_;
  int wait_ = 0;
  // The input state the script holds between frames.
  float x_ = -1, y_ = -1;
  std::array<bool, 3> buttons_{};
  std::set<int> keys_;
  panel::Mods mods_ = panel::kNoMods;
  bool active_ = false;
  bool started_ = false;
};

}  // namespace ctvdb::viewer
