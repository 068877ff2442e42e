// The raycast off the UI thread (issue 15, item 4): one worker thread owns the GL raycaster on its
// own context, so the brick atlas, the LH and feature-size textures and the shader compiles live
// and happen there. The UI thread submits what it wants drawn (the scene: scan, transfer
// functions, aux volumes, atlas budget; and the frame's parameters) once something changed; the
// newest submission replaces one not yet started. The worker draws and reads the image back; the
// UI uploads the newest finished image into its own texture and shows it. The UI never waits on
// the worker.
//
// The worker's context (RenderContextKind):
// - on Mesa's llvmpipe, a headless EGL context of its own (gpu/egl_context.h), on a screen of its
//   own. llvmpipe rasterizes the scenes of all the contexts of one screen in one queue, and is not
//   safe with two threads drawing in contexts of one screen (gpu/draw_lock.h): on one screen the UI
//   waited for the band being drawn, a shader compile or an upload. On its own screen the worker
//   has its own rasterizer threads and takes no turns; the two share only the CPU.
// - elsewhere (a GPU driver; no EGL; or CTVDB_RENDER_CONTEXT=shared), a hidden GLFW window sharing the
//   window's objects (gpu/worker_context.h); the two threads take turns at GL (gpu/draw_lock.h).
//
// The frame is drawn in bands of rows of about kBandMs each (gpu/banded_render.h). Between bands
// the worker looks for a newer request: a full-step frame is then stale and dropped at once (the
// camera moved again, a TF changed); coarse frames (progressive refinement while the camera moves)
// are always finished and shown. Sharing a screen, a UI frame also waits for one band only.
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
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "render/render_params.h"
#include "ui/panel/atlas_budget.h"
#include "ui/viewer/gl_texture.h"
#include "ui/viewer/preprocessing.h"

namespace ctvdb::gpu {
class WorkerGlContext;
}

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

// Where the worker draws (see the top of this file).
enum class RenderContextKind { OwnScreen, SharedWithWindow };
const char* renderContextName(RenderContextKind kind);  // "own screen", "shared with the window"

struct RenderedFrame {
  unsigned texture = 0;  // the UI context's texture, RGBA8, top row first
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
  RenderContextKind context = RenderContextKind::SharedWithWindow;
};

class RenderWorker {
 public:
  // On the main thread, with the window's context current (it stays current). Throws
  // gpu::GlUnavailable when the worker can have no context.
  explicit RenderWorker(gpu::GlfwContext& window);
  ~RenderWorker();  // stops and joins the worker
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  void submit(const RenderScene& scene, const RenderRequest& request);
  // The newest finished frame not taken yet, uploaded into the UI's texture (the UI thread, its
  // context current). The texture shows the frame taken last.
  std::optional<RenderedFrame> takeFrame();
  RendererStatus status() const;
  bool busy() const { return busy_.load(); }                 // a request pending or being drawn
  bool drawingFull() const { return drawingFull_.load(); }   // a full-step frame being drawn now
  // The raster time a band aims at: a full-step frame's, and a coarse one's (progressive
  // refinement: a few bands, so the view keeps up with the camera).
  static constexpr double kBandMs = 12.0, kCoarseBandMs = 30.0;

 private:
  bool start(gpu::WorkerGlContext* shared);  // the worker started with its context (else joined)
  void run(gpu::WorkerGlContext* shared);
  void loop();
  void drawJob(const RenderScene& scene, const RenderRequest& request);
  void applyScene(const RenderScene& scene);
  bool superseded() const;  // a newer request is pending
  void publish(gpu::Image image, const RenderRequest& request, double ms);
  void publishError(const RenderRequest& request, const std::string& error);

  RenderContextKind kind_ = RenderContextKind::SharedWithWindow;
  gpu::DrawLock* turns_ = nullptr;  // the turns at GL with the UI: on a shared screen only
  std::unique_ptr<gpu::WorkerGlContext> shared_;  // the hidden window, when shared
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<std::pair<RenderScene, RenderRequest>> pending_;
  std::string contextError_;  // the worker could make no context (under mutex_)
  bool started_ = false;      // the worker's context is current, or it failed (under mutex_)
  std::atomic<bool> busy_{false}, drawingFull_{false};
  RendererStatus status_;

  // The worker's own (touched on the worker thread only).
  RenderScene applied_;
  std::unique_ptr<gpu::GlRaycaster> raycaster_;
  // full, coarse: the last such frame's costliest pixels. A full-step frame probes with a small
  // first band (its prior is often a coarse frame's view); a coarse one follows the last coarse one.
  std::array<gpu::BandCost, 2> bandCost_{gpu::BandCost{}, gpu::BandCost{2e-4, false}};

  // The frame handed over: the newest finished image (under mutex_); the UI's texture.
  std::optional<gpu::Image> readyImage_;
  std::optional<RenderedFrame> readyFrame_;
  GlTexture shown_;
};

}  // namespace ctvdb::viewer
