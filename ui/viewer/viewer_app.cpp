#include "ui/viewer/viewer_app.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "gpu/draw_lock.h"
#include "io/png_writer.h"
#include "ui/viewer/gl_texture.h"
#include "ui/viewer/key_map.h"

namespace ctvdb::viewer {

int runViewer(const ViewerOptions& options) {
  ViewerApp app(options);
  return app.run();
}

ViewerApp::ViewerApp(const ViewerOptions& options) : options_(options) {
  window_ = std::make_unique<gpu::GlfwContext>(options.width, options.height, "ctvdb view");
  glfwSwapInterval(0);
  device_ = window_->description();
  state_ = std::make_unique<ViewerState>(options);
  view3d_ = std::make_unique<View3d>(*window_);  // the render worker's context shares the window's
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is the viewer's, the same on every start
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_->window(), true);
  ImGui_ImplOpenGL3_Init("#version 410 core");
  if (!options.script.empty()) script_ = makeScriptPlayer();
  if (!options.session.empty()) state_->loadSession(options.session);
  else if (!options.scan.path.empty()) state_->openScan(options.scan);
  if (options.atlasBudget) state_->setAtlasBudget(*options.atlasBudget);  // the command line's over the session's
}

ViewerApp::~ViewerApp() {
  state_->pre.cancelAll();
  view3d_.reset();  // joins the render worker, which releases its context
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

std::unique_ptr<ScriptPlayer> ViewerApp::makeScriptPlayer() {
  ScriptPlayer::Host host;
  host.rect = [this](panel::ScriptTarget t) { return rect(t); };
  host.slicePoint = [this](panel::ScriptTarget t, double u, double v, float* x, float* y) { return slicePoint(t, u, v, x, y); };
  host.canvasView = [this] { return state_->canvas().view(); };
  host.ui = [this](const std::string& name, const std::vector<std::string>& args) {
    try {
      return uiCommand(name, args);
    } catch (const std::exception& e) {
      state_->messages.error(std::string("script: ui ") + name + ": " + e.what());
      return true;
    }
  };
  host.error = [this](const std::string& m) { state_->messages.error(m); };
  host.ready = [this] {
    return frameIndex_ >= 2 && !state_->pre.running(Preprocessing::Kind::Load) &&
           (!state_->pre.scan() || view3d_->haveFrame() || !view3d_->rect().valid());
  };
  return std::make_unique<ScriptPlayer>(panel::readInputScript(options_.script), std::move(host));
}

ScreenRect ViewerApp::rect(panel::ScriptTarget target) const {
  auto screen = [](const panel::Rect& r) { return ScreenRect{float(r.x), float(r.y), float(r.w), float(r.h)}; };
  switch (target) {
    case panel::ScriptTarget::Tf2d: return screen(tf2dPanel_.rect());
    case panel::ScriptTarget::Tf1d: return screen(tf1dPanel_.rect());
    case panel::ScriptTarget::View: return screen(view3d_->rect());
    case panel::ScriptTarget::Axial: return screen(slicePanel_.info(*state_, panel::ViewCell::Axial).rect);
    case panel::ScriptTarget::Coronal: return screen(slicePanel_.info(*state_, panel::ViewCell::Coronal).rect);
    case panel::ScriptTarget::Sagittal: return screen(slicePanel_.info(*state_, panel::ViewCell::Sagittal).rect);
    case panel::ScriptTarget::Window: {
      int w = 0, h = 0;
      glfwGetWindowSize(window_->window(), &w, &h);
      return {0, 0, static_cast<float>(w), static_cast<float>(h)};
    }
  }
  return {};
}

bool ViewerApp::slicePoint(panel::ScriptTarget target, double u, double v, float* x, float* y) const {
  const panel::ViewCell cell = target == panel::ScriptTarget::Coronal    ? panel::ViewCell::Coronal
                               : target == panel::ScriptTarget::Sagittal ? panel::ViewCell::Sagittal
                                                                         : panel::ViewCell::Axial;
  return slicePanel_.toWindow(*state_, cell, u, v, x, y);
}

int ViewerApp::run() {
  while (!state_->quit && !window_->shouldClose()) {
    const auto t0 = Clock::now();
    const bool scripted = script_ && !script_->done();
    // Nothing for the UI to do but wait: no script, no drag. The loop sleeps until input, a
    // worker's finished frame or slice (they post an event), or a short timeout (progress bars;
    // the camera's still timer, after which the full-step frame is asked for).
    const bool idle = !scripted && state_->camera.dragging() == panel::CameraDrag::None && !ImGui::IsAnyMouseDown() &&
                      frameIndex_ > 2;
    if (idle) glfwWaitEventsTimeout(state_->pre.busy() || view3d_->lastCoarse() ? 0.03 : 0.1);
    else glfwPollEvents();
    {
      // The render worker draws between this frame's GL work (gpu/draw_lock.h).
      std::lock_guard<gpu::DrawLock> gl(gpu::drawLock());
      frame();
    }
    recordFrame(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), idle);
    ++frameIndex_;
    if (options_.maxFrames > 0 && frameIndex_ >= options_.maxFrames) state_->quit = true;
  }
  if (!options_.frameStats.empty())
    stats_.write(options_.frameStats, device_, state_->pre.scan() ? state_->pre.scan()->args.path : std::string());
  if (!options_.dumpState.empty()) writeDumpState(options_.dumpState);
  return 0;
}

void ViewerApp::recordFrame(double ms, bool idle) {
  if (view3d_->arrivedThisFrame()) stats_.addRender(view3d_->lastRenderMs(), view3d_->lastCoarse());
  if (idle) return;  // the time it slept is not a frame's
  FrameRecord r;
  r.ms = ms;
  r.rendered = view3d_->arrivedThisFrame();
  r.renderMs = r.rendered ? view3d_->lastRenderMs() : 0.0;
  r.otherMs = ms;  // the raycast runs on the render worker's thread
  r.coarse = view3d_->lastCoarse();
  r.jobsRunning = state_->pre.busy();
  r.lhRunning = state_->pre.running(Preprocessing::Kind::Lh);
  r.raycasting = view3d_->busy();
  r.fullRaycast = view3d_->drawingFull();
  stats_.add(r);
}

bool ViewerApp::viewsComplete() const { return view3d_->complete(*state_) && slicePanel_.complete(*state_); }

bool ViewerApp::frameComplete() const {
  const ViewerState& s = *state_;
  if (s.pre.running(Preprocessing::Kind::Load)) return false;
  if (!s.pre.scan()) return true;  // no scan (or it failed): the window as it is
  if (render::isLh(s.params.mode) && s.pre.running(Preprocessing::Kind::Lh)) return false;
  if (render::isFs(s.params.mode) && s.pre.running(Preprocessing::Kind::FeatureSize)) return false;
  return viewsComplete();
}

void ViewerApp::frame() {
  ImGui_ImplOpenGL3_NewFrame();
  if (frameIndex_ == 0) {
    // ImGui places glyphs on whole pixels: the font atlas sampled nearest looks the same and costs a
    // software renderer far less than linear filtering over the whole window.
    const auto font = static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(ImGui::GetIO().Fonts->TexID));
    glTextureParameteri(font, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(font, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  ImGui_ImplGlfw_NewFrame();
  if (script_) script_->apply();
  ImGui::NewFrame();
  handleJobEvents();
  handleHotkeys();
  int w = 0, h = 0;
  glfwGetWindowSize(window_->window(), &w, &h);
  drawMenuBar();
  const float top = ImGui::GetFrameHeight(), body = h - top;
  const float left = std::floor(w * 0.6f), split = std::floor(body * 0.55f);
  layoutWindow("Views", 0, top, left, body);
  drawViews();
  layoutWindow("2D transfer function", left, top, w - left, split);
  if (ImGui::Begin("2D transfer function", nullptr, ImGuiWindowFlags_NoCollapse)) tf2dPanel_.draw(*state_);
  ImGui::End();
  layoutWindow("Panels", left, top + split, w - left, body - split, true);
  drawPanels();
  drawMessages();
  if (state_->showHelp) drawHelp();
  ImGui::Render();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_->window(), &fw, &fh);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fw, fh);
  glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  afterFrame(frameComplete());
  window_->swapBuffers();
}

void ViewerApp::afterFrame(bool complete) {
  if (complete && state_->pre.scan() && !firstImageShown_) {
    firstImageShown_ = true;
    stats_.setFirstImage(std::chrono::duration<double>(Clock::now() - start_).count());
    state_->messages.info("first image after " + std::to_string(stats_.firstImageSeconds()).substr(0, 5) + " s");
  }
  if (!state_->pendingScreenshot.empty()) {
    takeScreenshot(state_->pendingScreenshot);
    state_->pendingScreenshot.clear();
  }
  if (options_.screenshot.empty() || (script_ && !script_->done())) return;
  // After the script (or at once without one): the first complete frame; give up waiting after
  // two minutes so a stuck job cannot hang a scripted run.
  const bool waitedTooLong =
      ++completeWaitFrames_ > 20000 || std::chrono::duration<double>(Clock::now() - start_).count() > 120.0;
  if (!complete && !waitedTooLong) return;
  if (!complete) state_->messages.error("screenshot taken before the frame was complete (waited too long)");
  takeScreenshot(options_.screenshot);
  state_->quit = true;
}

void ViewerApp::layoutWindow(const char* name, float x, float y, float w, float h, bool last) {
  static ImVec2 lastSize(0, 0);
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // Laid out on the first frame and whenever the window's size changes; moved freely otherwise.
  const ImGuiCond cond =
      frameIndex_ == 0 || display.x != lastSize.x || display.y != lastSize.y ? ImGuiCond_Always : ImGuiCond_Once;
  ImGui::SetNextWindowPos(ImVec2(x, y), cond);
  ImGui::SetNextWindowSize(ImVec2(w, h), cond);
  if (last) lastSize = display;
  (void)name;
}

void ViewerApp::handleJobEvents() {
  ViewerState& s = *state_;
  for (const auto& e : s.pre.poll()) {
    if (!e.ok) {
      if (e.message.find("cancelled") != std::string::npos) s.messages.info(e.message);
      else s.messages.error(e.message);
      continue;
    }
    s.messages.info(e.message);
    if (e.kind == Preprocessing::Kind::Load) {
      s.onScanLoaded();
      stats_.setScanLoad(s.pre.scan()->loadSeconds);
    }
  }
  if (s.pre.lh() && lhSeen_ != s.pre.scanGeneration()) {
    lhSeen_ = s.pre.scanGeneration();
    char line[160];
    std::snprintf(line, sizeof line, "LH: homogeneity threshold %g (derived), %lld traced voxels", s.pre.lh()->lh.threshold(),
                  static_cast<long long>(s.pre.lh()->lh.tracedVoxels()));
    s.messages.info(line);
  }
  if (s.pre.features() && featuresSeen_ != s.pre.scanGeneration()) {
    featuresSeen_ = s.pre.scanGeneration();
    s.onFeaturesReady();
  }
}

void ViewerApp::takeScreenshot(const std::string& path) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_->window(), &fw, &fh);
  io::RgbImage image;
  image.width = fw;
  image.height = fh;
  image.rgb = readWindowRgb(fw, fh);
  try {
    io::writePng(path, image);
    state_->messages.info("screenshot " + path);
  } catch (const std::exception& e) {
    state_->messages.error(e.what());
  }
}

}  // namespace ctvdb::viewer
