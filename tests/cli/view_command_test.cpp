// `ctvdb view` under Xvfb: scripted runs through the same input handlers as real input, checked
// by the state they leave (the saved session, --dump-state) and by the screenshot (the rendered
// part in the 3D view's rectangle, the panels around it). Skips only where xvfb-run is missing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "io/png_writer.h"
#include "io/transfer_function_2d.h"
#include "tests/cli/viewer_support.h"
#include "tests/prerequisites.h"
#include "tests/test_support.h"

using namespace ctvdb::test;
using nlohmann::json;

namespace {

// The helpers of tests/cli/viewer_support.h under this file's older names.
ViewerRun runUnderXvfb(const std::string& args, const TempDir& dir) { return runViewerUnderXvfb(args, dir); }

class ViewCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const std::string cmd = std::string("env CTVDB_QUIET=1 ") + CTVDB_EXE + " phantom " + dir_->file("part.mhd") +
                            " --dims 64 64 64 >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    // The viewer draws with GL under Xvfb: a failure where CTVDB_REQUIRE_GL is set.
    if (!glPresent(haveXvfb(), "xvfb-run is not installed")) GTEST_SKIP() << "xvfb-run is not installed";
  }
  static std::string scan() { return dir_->file("part.mhd"); }
  static TempDir* dir_;
};
TempDir* ViewCommand::dir_ = nullptr;

TEST_F(ViewCommand, ScriptPlacesWidgetsSwitchesModesAndSavesTheSession) {
  TempDir dir;
  // Ctrl+1..4 pick the tool (A.5), left clicks on empty canvas place it, the wheel sets the alpha of
  // the last widget, Alt+2 / Alt+1 switch the mode, Shift-drag moves without snapping.
  writeText(dir.file("script.txt"),
            "wait 2\n"
            "key ctrl+1\n"
            "tf2d click left 130 240      # solid over the material, low gradient\n"
            "tf2d drag left 130 240 130 236 4\n"
            "key ctrl+3\n"
            "tf2d click left 40 40        # gauss\n"
            "key ctrl+2\n"
            "tf2d click left 110 120      # peak\n"
            "key ctrl+4\n"
            "tf2d click left 200 60       # free\n"
            "tf2d wheel 200 60 -2         # the free widget's alpha: 1 - 2 * 0.05\n"
            "view drag right 0.5 0.5 0.6 0.5 4  # pan\n"
            "key alt+2\n"
            "wait 3\n"
            "key alt+1\n"
            "key ctrl+h\n"
            "tf2d click left 230 230      # a fifth widget ...\n"
            "tf2d click right 230 230     # ... deleted by a right click\n"
            "key alt+o                    # colour-coded histogram\n"
            "key ctrl+plus                # zoom into the histogram\n"
            "ui save-session " + dir.file("session.json") + "\n");
  const ViewerRun r = runUnderXvfb(scan() + " --size 960x680 --step 2 --script " + dir.file("script.txt") + " --screenshot " +
                                 dir.file("shot.png") + " --dump-state " + dir.file("state.json"),
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;

  const json session = readJson(dir.file("session.json"));
  EXPECT_EQ(session["tf2d_mode"], "gm");
  EXPECT_EQ(session["render"]["mode"], "gm2d");
  const json& widgets = session["tf2d"]["gm"];
  ASSERT_EQ(widgets.size(), 4u) << widgets.dump();
  EXPECT_EQ(widgets[0]["kind"], "solid");
  EXPECT_EQ(widgets[1]["kind"], "gauss");
  EXPECT_EQ(widgets[2]["kind"], "peak");
  EXPECT_EQ(widgets[3]["kind"], "free");
  // Placed centred on the clicks (32 x 32 canvas units); the solid was dragged up by 4.
  EXPECT_NEAR(widgets[1]["x"].get<double>() + widgets[1]["w"].get<double>() / 2, 40.0, 1.0);
  EXPECT_NEAR(widgets[1]["y"].get<double>() + widgets[1]["h"].get<double>() / 2, 40.0, 1.0);
  EXPECT_NEAR(widgets[2]["x"].get<double>() + widgets[2]["w"].get<double>() / 2, 110.0, 1.0);
  EXPECT_LT(widgets[0]["y"].get<double>(), 256.0 - 32.0 - 0.5);  // moved up from the bottom clamp
  // A free widget's colour is one rgba when its four vertices agree, else four.
  const json& freeRgba = widgets[3]["rgba"];
  if (freeRgba[0].is_array())
    for (const auto& corner : freeRgba) EXPECT_NEAR(corner[3].get<double>(), 0.9, 1e-9);
  else
    EXPECT_NEAR(freeRgba[3].get<double>(), 0.9, 1e-9);
  EXPECT_TRUE(session["tf2d"]["lh"].empty());  // the LH panel kept its own (empty) function

  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  EXPECT_TRUE(state["help_lines"].get<bool>());
  EXPECT_TRUE(state["histogram_colour"].get<bool>());
  EXPECT_GT(std::abs(state["camera"]["target"][0].get<double>()) + std::abs(state["camera"]["target"][1].get<double>()), 0.5);
  EXPECT_NEAR(state["canvas_zoom"].get<double>(), 1.25, 1e-9);
  EXPECT_TRUE(session["histogram"]["colour"].get<bool>());
  EXPECT_EQ(state["tf2d_mode"], "gm");

  const auto shot = ctvdb::io::readPng(dir.file("shot.png"));
  EXPECT_EQ(shot.width, 960);
  EXPECT_EQ(shot.height, 680);
  // The part in the 3D view, and the panels: the 2D canvas shows the histogram and widgets.
  EXPECT_GT(nonBackgroundFraction(shot, state["rects"]["view"]), 0.03);
  EXPECT_GT(nonBackgroundFraction(shot, state["rects"]["tf2d"]), 0.05);
}

TEST_F(ViewCommand, ASessionReloadsTheScanTfsCameraClipAndMode) {
  TempDir dir;
  // A hand-written session (ui/panel/session.h's format): the LH mode's TF has a Gauss blob, the
  // GM one a solid; the mode is LH; the camera and clip box are set.
  writeText(dir.file("s.json"), R"({"ctvdb-session": 1, "scan": {"path": ")" + scan() + R"("},
    "render": {"mode": "lh-shaded", "step": 2},
    "camera": {"azimuth": 120, "elevation": -10, "distance": 1.2},
    "clip": {"enabled": true, "min": [0, 0, 0], "max": [63, 31, 63]},
    "tf2d_mode": "lh",
    "tf2d": {"gm": [{"kind": "solid", "x": 10, "y": 200, "w": 40, "h": 50, "rgba": [1, 0, 0, 1]}],
             "lh": [{"kind": "gauss", "x": 100, "y": 100, "w": 60, "h": 60, "rgba": [0, 1, 0, 0.5]}]}})");
  const ViewerRun r = runUnderXvfb("--session " + dir.file("s.json") + " --size 800x600 --screenshot " + dir.file("shot.png") +
                                       " --dump-state " + dir.file("state.json"),
                                   dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  EXPECT_EQ(state["scan"], scan());
  EXPECT_EQ(state["render_mode"], "lh-shaded");
  EXPECT_EQ(state["effective_mode"], "lh-shaded");  // the screenshot waited for the LH values
  EXPECT_TRUE(state["lh_ready"].get<bool>());
  EXPECT_EQ(state["tf2d_mode"], "lh");
  EXPECT_DOUBLE_EQ(state["camera"]["azimuth"].get<double>(), 120.0);
  EXPECT_DOUBLE_EQ(state["camera"]["distance"].get<double>(), 1.2);
  EXPECT_TRUE(state["clip"]["enabled"].get<bool>());
  EXPECT_DOUBLE_EQ(state["clip"]["max"][1].get<double>(), 31.0);
  const auto lh = ctvdb::io::parseTransferFunction2D(state["tf2d"]["lh"].get<std::string>(), "state");
  ASSERT_EQ(lh.widgets.size(), 1u);
  EXPECT_EQ(lh.widgets[0].kind, ctvdb::io::WidgetKind::Gauss);
  const auto gm = ctvdb::io::parseTransferFunction2D(state["tf2d"]["gm"].get<std::string>(), "state");
  ASSERT_EQ(gm.widgets.size(), 1u);
  EXPECT_EQ(gm.widgets[0].kind, ctvdb::io::WidgetKind::Solid);
}

TEST_F(ViewCommand, BrokenTf2dShowsAnErrorAndKeepsTheState) {
  TempDir dir;
  writeText(dir.file("broken.tf2d"), "transfer function definition.2D :\nnode: type: 2 7 color: 1 2 3\n");
  writeText(dir.file("script.txt"),
            "tf2d click left 100 100\n"
            "ui load-tf2d " + dir.file("broken.tf2d") + "\n"
            "ui load-session " + dir.file("missing-session.json") + "\n"
            "tf2d click left 200 200\n");
  const ViewerRun r = runUnderXvfb(scan() + " --size 800x600 --step 2 --script " + dir.file("script.txt") + " --screenshot " +
                                 dir.file("shot.png") + " --dump-state " + dir.file("state.json"),
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  ASSERT_EQ(state["errors"].size(), 2u) << state["errors"].dump();
  EXPECT_NE(state["errors"][0].get<std::string>().find("broken.tf2d: line 2"), std::string::npos) << state["errors"][0];
  EXPECT_NE(state["errors"][1].get<std::string>().find("missing-session.json"), std::string::npos);
  // Both widgets are there: the broken file changed nothing, and the viewer kept going.
  const auto tf = ctvdb::io::parseTransferFunction2D(state["tf2d"]["gm"].get<std::string>(), "state");
  ASSERT_EQ(tf.widgets.size(), 2u);
  EXPECT_NEAR(tf.widgets[0].x + tf.widgets[0].w / 2, 100.0, 1.0);
  EXPECT_EQ(state["scan"], scan());
  EXPECT_TRUE(ctvdb::io::readPng(dir.file("shot.png")).width == 800);
}

TEST_F(ViewCommand, AScanThatFailsToLoadShowsAnError) {
  TempDir dir;
  writeText(dir.file("bad.mhd"), "NDims = 3\nDimSize = 10 10 10\nElementType = MET_USHORT\nElementDataFile = none.raw\n");
  const ViewerRun r = runUnderXvfb(dir.file("bad.mhd") + " --size 640x480 --screenshot " + dir.file("shot.png") + " --dump-state " +
                                 dir.file("state.json"),
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  ASSERT_FALSE(state["errors"].empty());
  // The reader's message: the file that is missing and why.
  EXPECT_NE(state["errors"][0].get<std::string>().find("none.raw: cannot open"), std::string::npos) << state["errors"][0];
  EXPECT_EQ(state["scan"], "");
  EXPECT_EQ(ctvdb::io::readPng(dir.file("shot.png")).height, 480);
}

TEST_F(ViewCommand, PoresTableGoesToAPoreAndExports) {
  TempDir dir;
  writeText(dir.file("script.txt"),
            "ui feature-size\n"
            "ui wait-jobs\n"
            "ui select-pore 0\n"
            "ui export-pores " + dir.file("pores.vdb") + " " + dir.file("pores.csv") + "\n");
  const ViewerRun r = runUnderXvfb(scan() + " --size 800x600 --step 2 --script " + dir.file("script.txt") + " --screenshot " +
                                 dir.file("shot.png") + " --dump-state " + dir.file("state.json") + " --frame-stats " +
                                 dir.file("frames.json"),
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  ASSERT_GT(state["pores"].get<int>(), 0);
  EXPECT_GT(state["selected_pore"].get<int>(), 0);
  EXPECT_TRUE(state["clip"]["enabled"].get<bool>());  // cut open around the pore
  const std::string csv = readText(dir.file("pores.csv"));
  EXPECT_EQ(csv.rfind("id,voxels,volume,equivalent_diameter,centroid_i,centroid_j,centroid_k", 0), 0u);
  // The camera looks at the selected pore: its target is the pore's centroid less the box centre.
  const std::string row = "\n" + std::to_string(state["selected_pore"].get<int>()) + ",";
  const std::size_t at = csv.find(row);
  ASSERT_NE(at, std::string::npos);
  double c[3];
  ASSERT_EQ(std::sscanf(csv.c_str() + at + row.size(), "%*[^,],%*[^,],%*[^,],%lf,%lf,%lf", &c[0], &c[1], &c[2]), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(state["camera"]["target"][i].get<double>(), c[i] - 31.5, 1e-3) << i;
  EXPECT_GT(readText(dir.file("pores.vdb")).size(), 100u);
  const json frames = readJson(dir.file("frames.json"));
  EXPECT_GT(frames["first_image_s"].get<double>(), 0.0);
  EXPECT_GT(frames["frames"]["count"].get<int>(), 0);
}

}  // namespace

// The GPU atlas budget (issue 7): a budget of a fraction of one brick's slot, from the command line
// or from a session, makes the atlas show every active brick at a coarser level; the level comes
// from the cache (the analysis at load stored it), and the part is not blank.
TEST_F(ViewCommand, ATinyAtlasBudgetShowsTheCachedCoarserLevel) {
  TempDir dir;
  const std::string part = dir.file("lod.mhd");
  ASSERT_EQ(std::system((std::string("env CTVDB_QUIET=1 ") + CTVDB_EXE + " phantom " + part +
                         " --dims 64 64 64 >/dev/null 2>&1").c_str()),
            0);
  auto check = [&](const std::string& stateFile, const std::string& shot, const std::string& setting) {
    const json state = readJson(stateFile);
    EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
    const json& atlas = state["atlas"];
    EXPECT_EQ(atlas["budget_setting"], setting);
    EXPECT_EQ(atlas["budget_bytes"].get<std::int64_t>(), static_cast<std::int64_t>(std::llround(std::stod(setting) * 1048576)));
    EXPECT_GE(state["frames"].get<int>(), 1);
    EXPECT_EQ(atlas["levels_loaded"].get<int>(), 1);  // 64^3: level 1 (32^3) is the only coarser one
    EXPECT_EQ(atlas["coarsest_level"].get<int>(), 1) << atlas.dump();
    EXPECT_EQ(atlas["finest_level"].get<int>(), 1) << atlas.dump();  // one slot: everything at level 1
    ASSERT_EQ(atlas["bricks_at_level"].size(), 2u);
    EXPECT_EQ(atlas["bricks_at_level"][0].get<int>(), 0);
    EXPECT_EQ(atlas["bricks_at_level"][1].get<int>(), atlas["active_bricks"].get<int>());
    EXPECT_GT(atlas["active_bricks"].get<int>(), 1);
    const ctvdb::io::RgbImage image = ctvdb::io::readPng(shot);
    EXPECT_GT(nonBackgroundFraction(image, state["rects"]["view"]), 0.05);
  };
  // From the command line; the session saved keeps it.
  writeText(dir.file("save.txt"), "ui save-session " + dir.file("saved.json") + "\n");
  ViewerRun r = runUnderXvfb(part + " --size 800x600 --atlas-budget-mb 0.05 --script " + dir.file("save.txt") +
                                 " --screenshot " + dir.file("a.png") + " --dump-state " + dir.file("a.json"),
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  check(dir.file("a.json"), dir.file("a.png"), "0.05");
  EXPECT_TRUE(std::filesystem::exists(part + ".ctvdb-cache")) << "the analysis was cached";
  json saved = readJson(dir.file("saved.json"));
  EXPECT_EQ(saved["render"]["atlas_budget_mb"].get<double>(), 0.05);
  // From a session.
  saved["render"]["atlas_budget_mb"] = 0.04;
  writeText(dir.file("s.json"), saved.dump(2));
  r = runUnderXvfb("--session " + dir.file("s.json") + " --size 800x600 --screenshot " + dir.file("b.png") +
                       " --dump-state " + dir.file("b.json"),
                   dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  check(dir.file("b.json"), dir.file("b.png"), "0.04");
  // Without a budget setting: auto, the whole scan at level 0 (llvmpipe: 512 MiB).
  r = runUnderXvfb(part + " --size 800x600 --screenshot " + dir.file("c.png") + " --dump-state " + dir.file("c.json"), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json c = readJson(dir.file("c.json"));
  EXPECT_EQ(c["atlas"]["budget_setting"], "auto");
  EXPECT_EQ(c["atlas"]["finest_level"].get<int>(), 0);
  EXPECT_EQ(c["atlas"]["coarsest_level"].get<int>(), 0);
}
