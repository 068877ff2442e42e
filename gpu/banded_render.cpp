#include "gpu/banded_render.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <chrono>

namespace ctvdb::gpu {
namespace {

constexpr double kProbeFraction = 8.0;

}  // namespace

std::optional<Image> renderInBands(GlRaycaster& raycaster, const render::RenderParams& params, double bandMs,
                                   BandCost& cost, const std::function<bool(int percent)>& stop, DrawLock* drawLock) {
  const int width = std::max(1, params.width), height = std::max(1, params.height);
  double worst = std::max(cost.msPerPixel, 1e-7), seen = 0.0;
  std::optional<Image> image;
  glEnable(GL_SCISSOR_TEST);
  for (int y = 0; y < height;) {  // GL's rows, from the bottom
    // The first band is a probe of an eighth: the prior may be another view's or step's.
    const double budget = y == 0 && cost.probe ? bandMs / kProbeFraction : bandMs;
    const int rows = std::clamp(static_cast<int>(budget / (worst * width)), 1, height - y);
    std::unique_lock<DrawLock> band;
    if (drawLock) band = std::unique_lock<DrawLock>(*drawLock);
    glScissor(0, y, width, rows);
    const auto t0 = std::chrono::steady_clock::now();
    if (y + rows < height) {
      raycaster.draw(params);
      glFinish();  // rasterized before the next band is queued
    } else {
      image = raycaster.render(params);  // the last band, and the read-back of the whole frame
    }
    if (band) band.unlock();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    seen = std::max(seen, ms / (double(rows) * width));
    worst = std::max(worst, seen);
    y += rows;
    if (y < height && stop && stop(io::percentOf(y, height))) break;
  }
  glDisable(GL_SCISSOR_TEST);
  if (seen > 0) cost.msPerPixel = seen;
  return image;
}

Image renderInterruptible(GlRaycaster& raycaster, const render::RenderParams& params, io::Interrupter* interrupter,
                          double bandMs) {
  if (!interrupter) return raycaster.render(params);
  interrupter->start("Rendering");
  BandCost cost;
  std::optional<Image> image = renderInBands(raycaster, params, bandMs, cost,
                                             [&](int percent) { return interrupter->wasInterrupted(percent); });
  if (!image) throw io::Cancelled();
  interrupter->wasInterrupted(100);
  interrupter->end();
  return std::move(*image);
}

}  // namespace ctvdb::gpu
