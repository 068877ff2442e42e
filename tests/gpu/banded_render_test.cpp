// A frame drawn in bands of rows (gpu/banded_render.h) is the same image, bit for bit, as one
// render, whatever the frame drawn before it left in the target; and a stop between bands gives
// the frame up. (The viewer's render worker draws this way so its UI never waits for a whole
// frame; it relies on GlRaycaster::draw leaving the scissor test alone.)
#include "gpu/banded_render.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/phantom.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "tests/gpu/gl_test_fixture.h"

using namespace ctvdb;

namespace {

class BandedRender : public gpu::GlContextTest {};

sparse::Volume phantom() {
  io::PhantomOptions o;
  o.dims = {40, 36, 32};
  io::PhantomSource source(o);
  return sparse::ingest(source);
}

render::RenderParams frame(double azimuth) {
  render::RenderParams p;
  p.mode = render::RenderMode::DvrShaded;
  p.width = 97;  // rows and columns not a multiple of any band
  p.height = 83;
  p.camera.azimuthDeg = azimuth;
  return p;
}

TEST_F(BandedRender, TheBandsMakeTheSameImageAsOneRender) {
  const sparse::Volume volume = phantom();
  gpu::GlRaycaster gl(volume, sparse::computeLeafStats(volume));
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  const gpu::Image whole = gl.render(frame(35));
  int lit = 0;
  for (std::size_t i = 0; i < whole.rgba.size(); i += 4) lit += whole.rgba[i] > 40 ? 1 : 0;
  ASSERT_GT(lit, 500);  // the part is in the frame
  gl.render(frame(120));  // another frame in the target first: every band must overwrite it
  for (double bandMs : {0.001, 5.0, 1e6}) {  // one row a band ... the whole frame in one
    gpu::BandCost cost;
    int bands = 0;
    const auto banded = gpu::renderInBands(gl, frame(35), bandMs, cost, [&](int) { return ++bands, false; });
    ASSERT_TRUE(banded.has_value());
    EXPECT_EQ(banded->width, whole.width);
    EXPECT_EQ(banded->height, whole.height);
    EXPECT_TRUE(banded->rgba == whole.rgba) << "bands of " << bandMs << " ms";
    EXPECT_GT(cost.msPerPixel, 0.0);
    if (bandMs < 0.01) {
      EXPECT_EQ(bands + 1, whole.height);  // a row a band
    }
    if (bandMs > 1e5) {
      EXPECT_EQ(bands, 0);  // one band
    }
  }
  int bands = 0;
  gpu::BandCost cost;
  EXPECT_FALSE(gpu::renderInBands(gl, frame(35), 0.001, cost, [&](int) { return ++bands == 3; }).has_value());
  EXPECT_EQ(bands, 3);
  // A plain render afterwards is whole (the scissor test is off again).
  EXPECT_TRUE(gl.render(frame(35)).rgba == whole.rgba);
}

// Records what a render tells its interrupter; asks to stop at the call numbered `stopAt`.
struct RecordingInterrupter : io::Interrupter {
  explicit RecordingInterrupter(int stopAtCall = -1) : stopAt(stopAtCall) {}
  void start(const char* name) override { stages.push_back(name); }
  void end() override { ++ended; }
  bool wasInterrupted(int percent) override {
    percents.push_back(percent);
    return static_cast<int>(percents.size()) == stopAt;
  }
  int stopAt;
  std::vector<std::string> stages;
  std::vector<int> percents;
  int ended = 0;
};

TEST_F(BandedRender, AnInterrupterSeesTheRowsPercentAndCanStopTheFrame) {
  const sparse::Volume volume = phantom();
  gpu::GlRaycaster gl(volume, sparse::computeLeafStats(volume));
  gl.setTransferFunction(io::transferFunctionPreset("part"));
  const gpu::Image whole = gl.render(frame(35));
  EXPECT_TRUE(gpu::renderInterruptible(gl, frame(35), nullptr).rgba == whole.rgba);

  RecordingInterrupter watched;
  EXPECT_TRUE(gpu::renderInterruptible(gl, frame(35), &watched, 0.001).rgba == whole.rgba);  // a row a band
  EXPECT_EQ(watched.stages, std::vector<std::string>{"Rendering"});
  EXPECT_EQ(watched.ended, 1);
  ASSERT_EQ(static_cast<int>(watched.percents.size()), frame(35).height);  // between the 83 bands, then 100
  for (std::size_t i = 1; i < watched.percents.size(); ++i) EXPECT_LE(watched.percents[i - 1], watched.percents[i]);
  EXPECT_EQ(watched.percents.front(), 1);  // one row of 83
  EXPECT_EQ(watched.percents.back(), 100);

  RecordingInterrupter stopping(3);
  EXPECT_THROW(gpu::renderInterruptible(gl, frame(35), &stopping, 0.001), io::Cancelled);
  EXPECT_EQ(stopping.percents.size(), 3u);  // stopped at once
  EXPECT_EQ(stopping.ended, 0);
  EXPECT_TRUE(gl.render(frame(35)).rgba == whole.rgba);  // the scissor test is off again
}

}  // namespace
