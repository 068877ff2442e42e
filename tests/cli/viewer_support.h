// Running `ctvdb view` under Xvfb from tests, and reading what it leaves: --dump-state's JSON and
// the screenshot's pixels, with the slice views' voxel -> window pixel mapping. A run without
// xvfb-run fails (exit code 127), so a test that needs the viewer fails rather than skips.
#pragma once
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <string>

#include "io/png_writer.h"
#include "tests/test_support.h"

namespace ctvdb::test {

struct ViewerRun {
  int exitCode = -1;
  std::string err;
};

bool haveXvfb();
// `ctvdb view ARGS` on a private 1600x1000 X server, its stderr in DIR/stderr.txt.
ViewerRun runViewerUnderXvfb(const std::string& args, const TempDir& dir);
nlohmann::json readJson(const std::string& path);

// The RGB of window pixel (x, y).
std::array<int, 3> pixelAt(const io::RgbImage& image, int x, int y);
// Pixels inside rect [x, y, w, h] (window pixels) that differ from the raycaster's black
// background, below the read-out line at the top.
double nonBackgroundFraction(const io::RgbImage& image, const nlohmann::json& rect);
// The window pixel of slice voxel (u, v)'s centre in a slice view of --dump-state's "slices":
// its image rectangle and size, u to the right and v up (ui/panel/slice_view.h).
std::array<int, 2> sliceViewPixel(const nlohmann::json& view, double u, double v);
// The inverse: the slice voxel coordinates (u, v) (centres at whole numbers) at window pixel (x, y).
std::array<double, 2> sliceVoxelAt(const nlohmann::json& view, double x, double y);
// A `ctvdb phantom` of n^3 voxels at DIR/NAME.mhd (its truth at DIR/NAME_truth.json).
std::string writePhantom(const TempDir& dir, const std::string& name, int n);

// A suite whose tests share one 64^3 phantom, DIR/part.mhd (its truth DIR/part_truth.json),
// written once for the suite; Suite, the derived fixture, gives each suite its own.
template <typename Suite>
class PhantomSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    phantom_ = writePhantom(*dir_, "part", 64);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_FALSE(phantom_.empty()) << "ctvdb phantom failed"; }
  inline static TempDir* dir_ = nullptr;
  inline static std::string phantom_;
};

}  // namespace ctvdb::test
