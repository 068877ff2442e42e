// The raycast off the UI thread (issue 15, item 4): one worker thread owns the GL raycaster on its
// own context (gpu/worker_context.h, shared with the window's), so the brick atlas, the LH and
// feature-size textures and the shader compiles live and happen there. The UI thread submits what
// it wants drawn (the scene: scan, transfer functions, aux volumes, atlas budget; and the frame's
// parameters) once something changed; the newest submission replaces one not yet started. The
// worker draws, reads back, uploads the image into one of three textures of the shared context
// (fenced), and posts it; the UI shows the last finished frame. The UI never waits on the worker.
//
// The frame is drawn in bands of rows of about kBandMs each (gpu/banded_render.h): a software
// renderer (Mesa's llvmpipe) rasterizes the scenes of all the contexts of a screen in one queue,
// so a UI frame waits for one band, not for a whole full-step image. Between bands the worker
// looks for a newer request: a full-step frame is then stale and dropped at once (the camera
// moved again, a TF changed); coarse frames (progressive refinement while the camera moves) are
// always finished and shown.
#pragma once
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "gpu/banded_render.h"
#include "gpu/brick_atlas.h"
#include "gpu/gl_raycaster.h"
#include "gpu/glfw_context.h"
#include "gpu/worker_context.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "render/render_params.h"
#include "ui/panel/atlas_budget.h"
#include "ui/viewer/preprocessing.h"

namespace ctvdb::viewer {

// What the frame draws, besides its parameters. Versions tell the worker what changed.
struct RenderScene {
  std::shared_ptr<const LoadedScan> scan;
  int scanGeneration = -1;
  io::TransferFunction1D tf1d;
  std::uint64_t tf1dVersion = 0;
  io::TransferFunction2D tf2d;
  std::uint64_t tf2dVersion = 0;  // the caller's key of the 2D function (its version and mode)
  std::shared_ptr<const LhResult> lh;            // null until computed
  std::shared_ptr<const FeatureResult> features; // null until computed
  panel::AtlasBudgetSetting atlasBudget;
  std::uint64_t budgetVersion = 0;
};

struct RenderRequest {
  render::RenderParams params;
  bool coarse = false;
  std::uint64_t serial = 0;  // the caller's count
};

struct RenderedFrame {
  unsigned texture = 0;  // a texture of the shared context, RGBA8, top row first
  int width = 0, height = 0;
  RenderRequest request;
  double renderMs = 0;   // the raycaster's draw and read-back on the worker
  std::string error;     // the frame failed (texture 0)
};

// What the render panel shows of the raycaster, copied after every frame.
struct RendererStatus {
  bool ready = false;  // a raycaster for the scan exists
  gpu::BrickAtlasStats atlas;
  std::int64_t budgetBytes = 0;
  render::GpuMemoryInfo gpuMemory;
  std::array<int, 3> bricks{0, 0, 0};
  int levelsBuilt = 0;
  gpu::AuxTextureInfo aux;
  std::string error;  // the last failure (a scan the GPU cannot take, a frame that failed)
  std::int64_t framesDrawn = 0, framesDropped = 0;
};

class RenderWorker {
 public:
  // On the main thread, with the window's context current (it stays current).
  explicit RenderWorker(gpu::GlfwContext& window);
  ~RenderWorker();  // stops and joins the worker
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  void submit(const RenderScene& scene, const RenderRequest& request);
  // The newest finished frame not taken yet. The texture of the frame taken before stays valid
  // until this returns a newer one (the UI thread's GL calls; its context must be current).
  std::optional<RenderedFrame> takeFrame();
  RendererStatus status() const;
  bool busy() const { return busy_.load(); }                 // a request pending or being drawn
  bool drawingFull() const { return drawingFull_.load(); }   // a full-step frame being drawn now
  // The raster time a band aims at: a full-step frame's, and a coarse one's (progressive
  // refinement: a few bands, so the view keeps up with the camera).
  static constexpr double kBandMs = 12.0, kCoarseBandMs = 30.0;

 private:
  struct Slot;
  void loop();
  void applyScene(const RenderScene& scene);
  bool superseded() const;  // a newer request is pending
  void publish(const gpu::Image& image, const RenderRequest& request, double ms);
  void publishError(const RenderRequest& request, const std::string& error);

  gpu::WorkerGlContext context_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<std::pair<RenderScene, RenderRequest>> pending_;
  std::atomic<bool> busy_{false}, drawingFull_{false};
  RendererStatus status_;

  // The worker's own (touched on the worker thread only).
  RenderScene applied_;
  std::unique_ptr<gpu::GlRaycaster> raycaster_;
  // full, coarse: the last such frame's costliest pixels. A full-step frame probes with a small
  // first band (its prior is often a coarse frame's view); a coarse one follows the last coarse one.
  std::array<gpu::BandCost, 2> bandCost_{gpu::BandCost{}, gpu::BandCost{2e-4, false}};

  // The frames handed over: three textures, the one shown, the one ready, one to draw into.
  std::array<std::unique_ptr<Slot>, 3> slots_;
  int ready_ = -1, shown_ = -1;  // under mutex_
  std::optional<RenderedFrame> readyFrame_;
};

}  // namespace ctvdb::viewer
