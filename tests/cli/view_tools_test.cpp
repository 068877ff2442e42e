// The viewer's slice tools under Xvfb (issue 15, items 1, 2, 5 and 6): the `ui` commands for the
// layout, slices, crosshair, overlay and window and what --dump-state and the session keep of
// them; the ruler, the line profile and the rectangle's histogram; a click on a pore in a slice;
// the slices of a .vdb worked on out of core; the frame statistics while a full-step image is
// computed. These fail (exit code 127) where xvfb-run is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tests/cli/viewer_support.h"

using namespace ctvdb::test;
using nlohmann::json;

namespace {

class ViewTools : public PhantomSuite<ViewTools> {
 protected:
  // Runs the viewer on the phantom with a script; the state it dumps.
  static json run(const TempDir& dir, const std::string& script, const std::string& extra = "") {
    writeText(dir.file("script.txt"), "move 2 2\n" + script);
    const ViewerRun r = runViewerUnderXvfb(phantom_ + " --size 1280x800 --script " + dir.file("script.txt") + " --screenshot " +
                                               dir.file("shot.png") + " --dump-state " + dir.file("state.json") + " " + extra,
                                           dir);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readJson(dir.file("state.json"));
  }
};

TEST_F(ViewTools, CommandsSetTheViewsAndTheSessionKeepsThem) {
  TempDir dir;
  json state = run(dir,
                   "ui slice coronal 10\nui crosshair 5 6 7\nui slice sagittal 40\n"
                   "ui window 100 2000 sagittal\nui overlay pores off\nui layout sagittal\nui wait-views\n"
                   "ui save-session " + dir.file("s.json") + "\n");
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  EXPECT_EQ(state["crosshair"], json({40, 6, 7}));
  EXPECT_EQ(state["slices"]["axial"]["index"], 7);
  EXPECT_EQ(state["slices"]["coronal"]["index"], 6);
  EXPECT_EQ(state["slices"]["sagittal"]["window"], json({100.0, 2000.0}));
  EXPECT_NE(state["slices"]["axial"]["window"], json({100.0, 2000.0}));  // only the sagittal view's
  EXPECT_FALSE(state["overlay_pores"].get<bool>());
  // Maximised: the sagittal view has the whole area, the others are not drawn.
  EXPECT_EQ(state["layout"], "sagittal");
  EXPECT_TRUE(state["slices"]["sagittal"]["shown"].get<bool>());
  EXPECT_FALSE(state["slices"]["axial"]["shown"].get<bool>());
  EXPECT_EQ(state["rects"]["view"][2].get<double>(), 0.0);
  EXPECT_GT(state["slices"]["sagittal"]["rect"][2].get<double>(), 700.0);
  const json session = readJson(dir.file("s.json"));
  EXPECT_EQ(session["views"]["layout"], "sagittal");
  EXPECT_EQ(session["views"]["crosshair"], json({40, 6, 7}));
  EXPECT_EQ(session["views"]["windows"]["sagittal"], json({100.0, 2000.0}));
  EXPECT_TRUE(session["views"]["windows"]["axial"].is_null());  // still the materials'
  // The session brings them back; the 2x2 layout lays out all four views.
  TempDir again;
  const ViewerRun r = runViewerUnderXvfb("--session " + dir.file("s.json") + " --size 1280x800 --screenshot " + again.file("a.png") +
                                             " --dump-state " + again.file("a.json"),
                                         again);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json back = readJson(again.file("a.json"));
  EXPECT_EQ(back["layout"], "sagittal");
  EXPECT_EQ(back["crosshair"], json({40, 6, 7}));
  EXPECT_EQ(back["slices"]["sagittal"]["window"], json({100.0, 2000.0}));
  state = run(dir, "ui layout 2x2\nui wait-views\n");
  for (const char* v : {"axial", "coronal", "sagittal"}) EXPECT_TRUE(state["slices"][v]["shown"].get<bool>()) << v;
  EXPECT_GT(state["rects"]["view"][2].get<double>(), 100.0);
  EXPECT_FALSE(state["slices"]["oblique"]["shown"].get<bool>());
  // Bad arguments are errors that name the command and change nothing.
  state = run(dir, "ui layout 3x3\nui slice frontal 3\nui window 5 1\nui wait-views\n");
  ASSERT_EQ(state["errors"].size(), 3u) << state["errors"].dump();
  EXPECT_NE(state["errors"][0].get<std::string>().find("ui layout"), std::string::npos);
  EXPECT_EQ(state["layout"], "2x2");
}

TEST_F(ViewTools, RulerProfileAndTheHistogramOfARectangle) {
  TempDir dir;
  // A ruler dragged with the mouse in the axial view, from voxel (10, 20) to (40, 20).
  json state = run(dir, "ui slice-tool ruler\naxial drag left 10 20 40 20 6\nui wait-views\n");
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  ASSERT_TRUE(state["measurement"].is_object());
  EXPECT_EQ(state["measurement"]["tool"], "ruler");
  EXPECT_EQ(state["measurement"]["view"], "axial");
  EXPECT_NEAR(state["measurement"]["length"].get<double>(), 30.0, 0.5);  // the phantom's voxels are 1 mm
  // A profile across the part's middle: air, then material.
  state = run(dir, "ui measure profile axial 0 31 63 31\nui wait-views\n");
  const json& p = state["measurement"]["profile"];
  ASSERT_EQ(p.size(), 64u);
  double lo = 1e30, hi = -1e30;
  for (const auto& v : p) lo = std::min(lo, v.get<double>()), hi = std::max(hi, v.get<double>());
  EXPECT_LT(lo, 8000.0);    // air
  EXPECT_GT(hi, 15000.0);   // aluminium
  EXPECT_NEAR(state["measurement"]["length"].get<double>(), 63.0, 1e-9);
  // A 21 x 21 voxel rectangle in the coronal view.
  state = run(dir, "ui measure box coronal 20 20 40 40\nui wait-views\n");
  const json& box = state["measurement"]["box"];
  EXPECT_EQ(box["pixels"].get<int>(), 21 * 21);
  double sum = 0;
  for (const auto& c : box["counts"]) sum += c.get<double>();
  EXPECT_EQ(sum, 441.0);
  EXPECT_LE(box["min"].get<double>(), box["mean"].get<double>());
  EXPECT_GE(box["max"].get<double>(), box["mean"].get<double>());
}

TEST_F(ViewTools, AClickOnAPoreSelectsItAndCentresTheViews) {
  TempDir dir;
  // The phantom's largest pore: its centre voxel is deep inside it.
  const json truth = readJson(dir_->file("part_truth.json"));
  const json* big = nullptr;
  for (const json& p : truth["pores"])
    if (!big || p["volume_voxels"].get<double>() > (*big)["volume_voxels"].get<double>()) big = &p;
  ASSERT_NE(big, nullptr);
  const auto& c = (*big)["center_index"];
  const long long i = std::llround(c[0].get<double>()), j = std::llround(c[1].get<double>()), k = std::llround(c[2].get<double>());
  const json state = run(dir, "ui feature-size\nui wait-jobs\nui slice axial " + std::to_string(k) + "\nui wait-views\naxial click left " +
                                  std::to_string(i) + " " + std::to_string(j) + "\nui wait-views\nui export-pores " +
                                  dir.file("p.vdb") + " " + dir.file("p.csv") + "\n");
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  const int id = state["selected_pore"].get<int>();
  ASSERT_GT(id, 0);
  const std::string csv = readText(dir.file("p.csv"));
  const std::string row = "\n" + std::to_string(id) + ",";
  const std::size_t at = csv.find(row);
  ASSERT_NE(at, std::string::npos);
  double centroid[3];
  ASSERT_EQ(std::sscanf(csv.c_str() + at + row.size(), "%*[^,],%*[^,],%*[^,],%lf,%lf,%lf", &centroid[0], &centroid[1], &centroid[2]), 3);
  EXPECT_NEAR(centroid[0], c[0].get<double>(), 2.0);  // the pore clicked
  // Every view centred on it: the crosshair, the camera's target, the cut.
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(state["crosshair"][a].get<long long>(), std::llround(centroid[a])) << a;
    EXPECT_NEAR(state["camera"]["target"][a].get<double>(), centroid[a] - 31.5, 1e-3) << a;
  }
  EXPECT_TRUE(state["clip"]["enabled"].get<bool>());
  EXPECT_GT(state["slices"]["coronal"]["zoom"].get<double>(), 1.0);
}

TEST_F(ViewTools, TheObliqueSliceFollowsTheClipBoxFace) {
  TempDir dir;
  const json state = run(dir, "ui clip 0 0 0 40 63 63\nui camera 0 10 1.6\nui layout oblique\nui window 0 45000\nui wait-views\n");
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  const json& o = state["slices"]["oblique"];
  ASSERT_TRUE(o["shown"].get<bool>());
  // The face x = 40 seen from +x: y (64 voxels) across, z (64) up, one pixel a voxel.
  EXPECT_EQ(o["width"].get<int>(), 64);
  EXPECT_EQ(o["height"].get<int>(), 64);
  const auto shot = ctvdb::io::readPng(dir.file("shot.png"));
  EXPECT_GT(nonBackgroundFraction(shot, o["image_rect"]), 0.3);
}

TEST_F(ViewTools, AVdbBeyondTheMemoryBudgetGivesTheSameSlicesFromItsWindows) {
  TempDir dir;
  const std::string vdb = dir.file("part.vdb");
  ASSERT_EQ(std::system((std::string("env CTVDB_QUIET=1 ") + CTVDB_EXE + " convert " + phantom_ + " " + vdb + " >/dev/null 2>&1").c_str()), 0);
  const std::string script = "move 2 2\nui crosshair 20 33 41\nui wait-views\n";
  writeText(dir.file("script.txt"), script);
  auto view = [&](const std::string& scan, const std::string& name, const std::string& extra) {
    const ViewerRun r = runViewerUnderXvfb(scan + " --no-cache --size 1280x800 --script " + dir.file("script.txt") + " --screenshot " +
                                               dir.file(name + ".png") + " --dump-state " + dir.file(name + ".json") + " " + extra,
                                           dir);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readJson(dir.file(name + ".json"));
  };
  const json whole = view(phantom_, "whole", "");
  const json chunked = view(vdb, "chunked", "--memory-budget-mb 1");
  EXPECT_FALSE(whole["slices_out_of_core"].get<bool>());
  EXPECT_TRUE(chunked["slices_out_of_core"].get<bool>());
  EXPECT_TRUE(chunked["errors"].empty()) << chunked["errors"].dump();
  const auto a = ctvdb::io::readPng(dir.file("whole.png")), b = ctvdb::io::readPng(dir.file("chunked.png"));
  for (const char* name : {"axial", "coronal", "sagittal"}) {
    const json& v = whole["slices"][name];
    ASSERT_EQ(v["image_rect"], chunked["slices"][name]["image_rect"]) << name;
    int differ = 0, all = 0;
    for (int y = 0; y < v["height"].get<int>(); y += 3)
      for (int x = 0; x < v["width"].get<int>(); x += 3) {
        const auto at = sliceViewPixel(v, x, y);
        ++all;
        if (pixelAt(a, at[0], at[1]) != pixelAt(b, at[0], at[1])) ++differ;
      }
    EXPECT_EQ(differ, 0) << name << ": " << differ << " of " << all << " pixels differ";
  }
}

TEST_F(ViewTools, FrameStatisticsWhileAFullStepImageIsComputed) {
  TempDir dir;
  const json state = run(dir, "ui wait-views\nui step 0.5\nwait 10\nui wait-views\n", "--frame-stats " + dir.file("frames.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  const json frames = readJson(dir.file("frames.json"));
  // The UI went on drawing frames while the worker computed the full-step image (the timing
  // targets are `ctvdb view --frame-stats` measurements, not test assertions).
  EXPECT_GT(frames["frames_while_full_raycast"]["count"].get<int>(), 0);
  EXPECT_GE(frames["render_full"]["count"].get<int>(), 2);
  EXPECT_GE(state["render_worker"]["frames_drawn"].get<int>(), 2);
  EXPECT_EQ(state["step"].get<double>(), 0.5);
  // llvmpipe: the render thread on a screen of its own (ui/viewer/render_worker.h).
  EXPECT_EQ(state["render_worker"]["context"], "own screen");
}

// The other way, a GPU driver's: the render thread's hidden window shares the window's objects
// and the two take turns at GL (also where EGL is missing). The same frames come, and the same
// picture below the read-out line.
TEST_F(ViewTools, TheRenderThreadSharingTheWindowsContextDrawsTheSameImage) {
  TempDir own, shared;
  const std::string script = "ui wait-views\n";
  const json a = run(own, script);
  ::setenv("CTVDB_RENDER_CONTEXT", "shared", 1);
  const json b = run(shared, script);
  ::unsetenv("CTVDB_RENDER_CONTEXT");
  // Where EGL has no vendor (glvnd finds none), the render thread falls back to sharing.
  TempDir noEgl;
  ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json", 1);
  const json c = run(noEgl, script);
  ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
  EXPECT_EQ(a["render_worker"]["context"], "own screen");
  EXPECT_EQ(b["render_worker"]["context"], "shared with the window");
  EXPECT_EQ(c["render_worker"]["context"], "shared with the window");
  EXPECT_GE(c["render_worker"]["frames_drawn"].get<int>(), 1);
  EXPECT_TRUE(b["errors"].empty()) << b["errors"].dump();
  EXPECT_GE(b["render_worker"]["frames_drawn"].get<int>(), 1);
  const auto pa = ctvdb::io::readPng(own.file("shot.png")), pb = ctvdb::io::readPng(shared.file("shot.png"));
  const json& rect = a["rects"]["view"];
  ASSERT_EQ(rect, b["rects"]["view"]);
  const int x0 = static_cast<int>(rect[0].get<double>()), y0 = static_cast<int>(rect[1].get<double>());
  int differ = 0;  // below the read-out line at the top (it shows the render times)
  for (int y = 24; y < static_cast<int>(rect[3].get<double>()); y += 4)
    for (int x = 0; x < static_cast<int>(rect[2].get<double>()); x += 4) {
      const int px = x0 + x, py = y0 + y;
      if (pixelAt(pa, px, py) != pixelAt(pb, px, py)) ++differ;
    }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(nonBackgroundFraction(pa, rect), 0.05);
}

}  // namespace
