// The 3D view: the raycaster's last finished frame (ui/viewer/render_worker.h draws it off the UI
// thread), orbit / pan / zoom through the orbit camera, progressive refinement (the coarse step
// and fewer pixels while the camera moves, the full step once it has been still kStillSeconds),
// the crosshair's point and the picked pore marked, and the read-outs.
#pragma once
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "gpu/glfw_context.h"
#include "ui/panel/slice_view.h"
#include "ui/viewer/render_worker.h"
#include "ui/viewer/viewer_state.h"

namespace ctvdb::viewer {

class View3d {
 public:
  static constexpr double kStillSeconds = 0.15;  // the camera counts as moving until still this long

  explicit View3d(gpu::GlfwContext& window) : worker_(std::make_unique<RenderWorker>(window)) {}

  // Submits what the view needs drawn and takes a finished frame: once a frame, before drawing.
  void update(ViewerState& s);
  // Draws into `cell` (window pixels) of the current ImGui window, with the mouse's camera input.
  void draw(ViewerState& s, const panel::Rect& cell);

  // The layout does not show the 3D view this frame: nothing is drawn for it.
  void hide() { rect_ = {}; }
  // The frame shows the current state at the full step (screenshots, `ui wait-jobs`).
  bool complete(const ViewerState& s) const;
  bool haveFrame() const { return shown_.has_value(); }
  const panel::Rect& rect() const { return rect_; }
  RendererStatus status() const { return worker_->status(); }
  bool busy() const { return worker_->busy(); }
  bool drawingFull() const { return worker_->drawingFull(); }
  // This UI frame: a new image arrived (its raycast's time), and what was shown.
  bool arrivedThisFrame() const { return arrived_; }
  double lastRenderMs() const { return shown_ ? shown_->renderMs : 0.0; }
  bool lastCoarse() const { return shown_ && shown_->request.coarse; }
  const render::RenderParams* shownParams() const { return shown_ ? &shown_->request.params : nullptr; }
  // The screen circle of the picked pore in the last frame drawn (centre x, y, radius), if visible.
  std::optional<std::array<double, 3>> poreCircle() const { return poreCircle_; }

  // The parameters of a frame of the view (w x h pixels), coarse while the camera moves.
  static render::RenderParams frameParams(const ViewerState& s, int width, int height, bool coarse);

 private:
  RenderScene scene(const ViewerState& s) const;
  void handleInput(ViewerState& s, double u, double v, double aspect);
  void drawMarkers(const ViewerState& s);

  std::unique_ptr<RenderWorker> worker_;
  panel::Rect rect_;
  unsigned long cameraVersionSeen_ = ~0ul;
  std::chrono::steady_clock::time_point cameraMovedAt_{};
  std::uint64_t serial_ = 0;
  std::optional<RenderScene> submittedScene_;
  std::optional<RenderRequest> submitted_;
  std::optional<RenderedFrame> shown_;
  bool arrived_ = false;
  std::string lastError_;
  std::optional<std::array<double, 3>> poreCircle_;
};

}  // namespace ctvdb::viewer
