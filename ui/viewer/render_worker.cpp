#include "ui/viewer/render_worker.h"

#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

#include "gpu/banded_render.h"
#include "gpu/draw_lock.h"
#include "gpu/egl_context.h"
#include "gpu/worker_context.h"

namespace ctvdb::viewer {

const char* renderContextName(RenderContextKind kind) {
  return kind == RenderContextKind::OwnScreen ? "own screen" : "shared with the window";
}

namespace {

bool isLlvmpipe(const gpu::GlContext& context) { return context.description().find("llvmpipe") != std::string::npos; }

// CTVDB_RENDER_CONTEXT=shared: the hidden window sharing the window's objects even on llvmpipe.
bool sharedAsked() {
  const char* v = std::getenv("CTVDB_RENDER_CONTEXT");
  return v && std::strcmp(v, "shared") == 0;
}

}  // namespace

RenderWorker::RenderWorker(gpu::GlfwContext& window) {
  if (isLlvmpipe(window) && !sharedAsked()) {
    kind_ = RenderContextKind::OwnScreen;
    if (start(nullptr)) return;  // else no EGL context of its own here: share the window's
  }
  kind_ = RenderContextKind::SharedWithWindow;
  turns_ = &gpu::drawLock();
  shared_ = std::make_unique<gpu::WorkerGlContext>(window);  // GLFW: on the main thread
  if (!start(shared_.get())) throw gpu::GlUnavailable(contextError_);
}

bool RenderWorker::start(gpu::WorkerGlContext* shared) {
  started_ = false;
  contextError_.clear();
  thread_ = std::thread([this, shared] { run(shared); });
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, [&] { return started_; });
  if (contextError_.empty()) return true;
  lock.unlock();
  thread_.join();
  return false;
}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderWorker::submit(const RenderScene& scene, const RenderRequest& request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::make_pair(scene, request);
    busy_ = true;
  }
  wake_.notify_one();
}

std::optional<RenderedFrame> RenderWorker::takeFrame() {
  std::optional<gpu::Image> image;
  std::optional<RenderedFrame> frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    image = std::move(readyImage_);
    frame = std::move(readyFrame_);
    readyImage_.reset();
    readyFrame_.reset();
  }
  if (image) {
    shown_.upload(image->width, image->height, image->rgba);
    frame->texture = shown_.id();
  }
  return frame;
}

RendererStatus RenderWorker::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

// The worker's context: its own (EGL on a screen of its own, made and destroyed here), or the
// hidden window sharing the window's objects, made on the main thread and current here.
void RenderWorker::run(gpu::WorkerGlContext* shared) {
  std::unique_ptr<gpu::EglContext> own;
  std::string error;
  try {
    if (shared) shared->makeCurrent();
    else own = std::make_unique<gpu::EglContext>();  // current on this thread
  } catch (const std::exception& e) {
    error = e.what();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    contextError_ = error;
    started_ = true;
    status_.context = kind_;
  }
  wake_.notify_all();
  if (!error.empty()) return;
  loop();
  {
    std::unique_lock<gpu::DrawLock> gl;
    if (turns_) gl = std::unique_lock<gpu::DrawLock>(*turns_);
    raycaster_.reset();
  }
  if (shared) shared->release();
}

void RenderWorker::loop() {
  for (;;) {
    std::pair<RenderScene, RenderRequest> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) break;
      job = std::move(*pending_);
      pending_.reset();
      drawingFull_ = !job.second.coarse;
    }
    try {
      drawJob(job.first, job.second);
    } catch (const std::exception& e) {
      publishError(job.second, e.what());
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.ready = raycaster_ != nullptr;
      if (raycaster_) {
        status_.atlas = raycaster_->atlas().stats();
        status_.budgetBytes = raycaster_->atlasBudget();
        status_.gpuMemory = raycaster_->gpuMemory();
        status_.bricks = raycaster_->atlas().bricks();
        status_.levelsBuilt = raycaster_->atlas().levelsBuilt();
        status_.aux = raycaster_->auxTexture();
      }
      drawingFull_ = false;
      busy_ = pending_.has_value();
    }
    glfwPostEmptyEvent();  // wakes the UI thread if it sleeps waiting for input
  }
}

void RenderWorker::drawJob(const RenderScene& scene, const RenderRequest& request) {
  {
    std::unique_lock<gpu::DrawLock> gl;
    if (turns_) gl = std::unique_lock<gpu::DrawLock>(*turns_);  // uploads
    applyScene(scene);
  }
  if (!raycaster_) throw std::runtime_error(status().error.empty() ? "no scan" : status().error);
  const auto t0 = std::chrono::steady_clock::now();
  // Full-step frames give up as soon as the UI wants another; coarse ones are always shown.
  const bool coarse = request.coarse;
  std::optional<gpu::Image> image =
      gpu::renderInBands(*raycaster_, request.params, coarse ? kCoarseBandMs : kBandMs, bandCost_[coarse ? 1 : 0],
                         [&](int) { return !coarse && superseded(); }, turns_);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (image) {
    publish(std::move(*image), request, ms);
  } else {
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.framesDropped;
  }
}

bool RenderWorker::superseded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stop_ || pending_.has_value();
}

void RenderWorker::applyScene(const RenderScene& scene) {
  if (scene.scan != applied_.scan || scene.scanGeneration != applied_.scanGeneration) {
    raycaster_.reset();
    applied_ = RenderScene{};
    applied_.scan = scene.scan;
    applied_.scanGeneration = scene.scanGeneration;
    applied_.tf1dVersion = applied_.tf2dVersion = applied_.budgetVersion = ~0ull;
    if (scene.scan) {
      try {
        raycaster_ = std::make_unique<gpu::GlRaycaster>(scene.scan->volume, scene.scan->analysis.stats);
        raycaster_->atlas().setLevels(scene.scan->levels);  // the levels of detail the analysis cached
        std::lock_guard<std::mutex> lock(mutex_);
        status_.error.clear();
      } catch (const std::exception& e) {
        raycaster_.reset();
        std::lock_guard<std::mutex> lock(mutex_);
        status_.error = scene.scan->args.path + ": " + e.what();
      }
    }
  }
  if (!raycaster_) return;
  if (scene.tf1dVersion != applied_.tf1dVersion) raycaster_->setTransferFunction(scene.tf1d);
  if (scene.tf2dVersion != applied_.tf2dVersion) raycaster_->setTransferFunction2D(scene.tf2d);
  if (scene.lh && scene.lh != applied_.lh) raycaster_->setLhVolume(scene.lh->pair);          // uploaded here, off the UI
  if (scene.features && scene.features != applied_.features) raycaster_->setFeatureSize(scene.features->bins);
  if (scene.budgetVersion != applied_.budgetVersion)
    raycaster_->setAtlasBudget(scene.atlasBudget.bytes(raycaster_->gpuMemory()));
  // What was applied; an aux volume stays on the raycaster when a frame of another mode comes.
  const auto lh = scene.lh ? scene.lh : applied_.lh;
  const auto features = scene.features ? scene.features : applied_.features;
  applied_ = scene;
  applied_.lh = lh;
  applied_.features = features;
}

void RenderWorker::publish(gpu::Image image, const RenderRequest& request, double ms) {
  RenderedFrame f;
  f.width = image.width;
  f.height = image.height;
  f.request = request;
  f.renderMs = ms;
  std::lock_guard<std::mutex> lock(mutex_);
  readyImage_ = std::move(image);  // a ready frame not taken yet is replaced
  readyFrame_ = std::move(f);
  ++status_.framesDrawn;
}

void RenderWorker::publishError(const RenderRequest& request, const std::string& error) {
  RenderedFrame f;
  f.request = request;
  f.error = error;
  std::lock_guard<std::mutex> lock(mutex_);
  status_.error = error;
  if (!readyFrame_) readyFrame_ = std::move(f);  // a finished image waiting to be shown wins
}

}  // namespace ctvdb::viewer
