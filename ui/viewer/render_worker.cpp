#include "ui/viewer/render_worker.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>

#include "gpu/banded_render.h"
#include "gpu/draw_lock.h"
#include "ui/viewer/gl_texture.h"

namespace ctvdb::viewer {

// One texture handed from the worker to the UI: `ready` fences the worker's upload (the UI's
// context waits on it before drawing), `released` the UI's last draw with it (the worker waits
// on it before writing the texture again).
struct RenderWorker::Slot {
  GlTexture texture;
  GLsync ready = nullptr, released = nullptr;
};

namespace {

void deleteSync(GLsync& s) {
  if (s) glDeleteSync(s);
  s = nullptr;
}

}  // namespace

RenderWorker::RenderWorker(gpu::GlfwContext& window) : context_(window) {
  thread_ = std::thread([this] { loop(); });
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
  std::lock_guard<std::mutex> lock(mutex_);
  if (!readyFrame_) return std::nullopt;
  if (ready_ >= 0) {
    Slot& s = *slots_[static_cast<std::size_t>(ready_)];
    if (s.ready) glWaitSync(s.ready, 0, GL_TIMEOUT_IGNORED);  // the GPU waits, not this thread
    deleteSync(s.ready);
    if (shown_ >= 0) {
      Slot& old = *slots_[static_cast<std::size_t>(shown_)];
      deleteSync(old.released);
      old.released = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);  // after every draw that showed it
      glFlush();
    }
    shown_ = ready_;
    ready_ = -1;
  }
  std::optional<RenderedFrame> frame = std::move(readyFrame_);
  readyFrame_.reset();
  return frame;
}

RendererStatus RenderWorker::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void RenderWorker::loop() {
  context_.makeCurrent();
  for (auto& s : slots_) s = std::make_unique<Slot>();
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
      {
        std::lock_guard<gpu::DrawLock> gl(gpu::drawLock());  // uploads
        applyScene(job.first);
      }
      if (!raycaster_) throw std::runtime_error(status().error.empty() ? "no scan" : status().error);
      const auto t0 = std::chrono::steady_clock::now();
      // Full-step frames give up as soon as the UI wants another; coarse ones are always shown.
      const bool coarse = job.second.coarse;
      const std::optional<gpu::Image> image =
          gpu::renderInBands(*raycaster_, job.second.params, coarse ? kCoarseBandMs : kBandMs, bandCost_[coarse ? 1 : 0], [&] { return !coarse && superseded(); },
                              &gpu::drawLock());
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (image) {
        publish(*image, job.second, ms);
      } else {
        std::lock_guard<std::mutex> lock(mutex_);
        ++status_.framesDropped;
      }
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
  {
    std::lock_guard<gpu::DrawLock> gl(gpu::drawLock());
    raycaster_.reset();
    for (auto& s : slots_) {
      deleteSync(s->ready);
      deleteSync(s->released);
      s.reset();
    }
  }
  context_.release();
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

void RenderWorker::publish(const gpu::Image& image, const RenderRequest& request, double ms) {
  int target = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (target == shown_ || target == ready_) ++target;
  }
  Slot& s = *slots_[static_cast<std::size_t>(target)];
  if (s.released) glClientWaitSync(s.released, GL_SYNC_FLUSH_COMMANDS_BIT, 1000000000ull);
  {
    std::lock_guard<gpu::DrawLock> gl(gpu::drawLock());
    deleteSync(s.released);
    s.texture.upload(image.width, image.height, image.rgba);
    deleteSync(s.ready);
    s.ready = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    glFlush();
  }
  RenderedFrame f;
  f.texture = s.texture.id();
  f.width = image.width;
  f.height = image.height;
  f.request = request;
  f.renderMs = ms;
  std::lock_guard<std::mutex> lock(mutex_);
  ready_ = target;  // a ready frame not taken yet is replaced: its slot is free again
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
