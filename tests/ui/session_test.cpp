// Sessions: a full round trip, defaults for a short hand-written file, and broken files.
#include <gtest/gtest.h>

#include "io/input_error.h"
#include "tests/test_support.h"
#include "ui/panel/session.h"

namespace ctvdb::panel {
namespace {

Session fullSession() {
  Session s;
  s.scan.path = "scans/part 1.mhd";
  s.scan.dims = {64, 32, 16};
  s.scan.type = "uint16";
  s.scan.spacing = {0.1, 0.2, 0.30000000000000004};
  s.scan.endian = "big";
  s.scan.headerBytes = 512;
  s.scan.air = 1000.5;
  s.scan.noCache = true;
  s.scan.quantize = true;
  s.render.mode = render::RenderMode::LhShaded;
  s.render.stepVoxels = 0.37;
  s.coarseStep = 3;
  s.atlasBudgetMb = 96.5;
  s.render.earlyTermination = 0.9;
  s.render.jitter = true;
  s.render.jitterSeed = 4000000000u;
  s.render.isoValue = 123.456;
  s.render.isoRefinement = 4;
  s.render.skipping = false;
  s.render.gradient = render::GradientOperator::Precomputed;
  s.render.background = {0.1f, 0.2f, 0.3f, 1.0f};
  s.render.light = {0.1, 0.2, 0.3, 40};
  s.render.camera = {12.5, -33.3, 2.25, 40, {0, 0, 0}};
  s.render.camera.target = {1.5, -2, 1.0 / 3.0};
  s.render.clip = {true, {1, 2, 3}, {40, 30, 15}, 2.5, false};
  s.tf1d = io::transferFunctionPreset("part");
  s.tf2dMode = Tf2dMode::FeatureSize;
  s.tf2d[0].widgets.push_back(io::Widget::make(io::WidgetKind::Peak, 10.1, 20, 30, 40, {1, 0.5, 0.25, 0.1}));
  io::Widget free = io::Widget::make(io::WidgetKind::Free, -1, 0, 258, 256, {0, 0, 0, 0});
  free.rgba[1] = {1, 1, 1, 1};
  free.rgba[2] = {0.2, 0.4, 0.6, 0.8};
  s.tf2d[1].widgets.push_back(free);
  s.tf2d[2].widgets.push_back(io::Widget::make(io::WidgetKind::Gauss, -5, 200, 50, 70, {0, 1, 0, 1}));
  s.tf2d[2].widgets.push_back(io::Widget::make(io::WidgetKind::Solid, 0, 0, 1, 1, {0, 0, 1, 0.5}));
  s.histogram.colour = true;
  s.histogram.capFraction = 0.125;
  s.views.layout = ViewLayout::Coronal;
  s.views.crosshair = std::array<std::int64_t, 3>{3, 4, 5};
  s.views.overlayPores = false;
  s.views.colouring = PoreColouring::Significance;
  s.views.windows[1] = GreyWindow{100.5, 2000};
  return s;
}

TEST(Session, RoundTripsEveryFieldExactly) {
  test::TempDir dir;
  const Session s = fullSession();
  writeSession(dir.file("a.session"), s);
  const Session back = readSession(dir.file("a.session"));
  EXPECT_TRUE(back == s) << formatSession(back);
  EXPECT_EQ(formatSession(back), formatSession(s));
  // The file is the documented text format.
  const std::string text = test::readText(dir.file("a.session"));
  EXPECT_NE(text.find("\"ctvdb-session\": 1"), std::string::npos);
  EXPECT_NE(text.find("\"mode\": \"lh-shaded\""), std::string::npos);
  EXPECT_NE(text.find("\"gradient\": \"precomputed\""), std::string::npos);
  EXPECT_NE(text.find("\"kind\": \"free\""), std::string::npos);
  // The pan is in the camera; cameraTarget mirrors it on reading.
  EXPECT_EQ(back.render.camera.target, s.render.camera.target);
  EXPECT_EQ(back.cameraTarget, s.render.camera.target);
  // A caller that sets only cameraTarget gets it written too.
  Session old = s;
  old.render.camera.target = {0, 0, 0};
  old.cameraTarget = {7, 8, 9};
  EXPECT_EQ(parseSession(formatSession(old), "f").render.camera.target, (std::array<double, 3>{7, 8, 9}));
  // A changed field is noticed by ==.
  Session other = s;
  other.render.clip.max[1] = 31;
  EXPECT_FALSE(other == s);
  other = s;
  other.views.windows[2] = GreyWindow{0, 1};
  EXPECT_FALSE(other == s);
  EXPECT_NE(text.find("\"layout\": \"coronal\""), std::string::npos);
}

TEST(Session, AShortSessionTakesTheDefaults) {
  const Session s = parseSession(R"({"ctvdb-session": 1, "scan": {"path": "x.mhd"}})", "short.json");
  Session want;
  want.scan.path = "x.mhd";
  EXPECT_TRUE(s == want);
  EXPECT_EQ(s.render.mode, render::RenderParams{}.mode);
  EXPECT_TRUE(s.tf2d[0].widgets.empty());
  EXPECT_FALSE(s.atlasBudgetMb);  // a session from before the atlas budget: "auto"
  EXPECT_NE(formatSession(s).find("\"atlas_budget_mb\": \"auto\""), std::string::npos);
  EXPECT_EQ(parseSession(R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"atlas_budget_mb": 8}})", "f").atlasBudgetMb,
            std::optional<double>(8.0));
  EXPECT_EQ(s.views.layout, ViewLayout::Grid);  // a session from before the slice views: 2x2
  EXPECT_FALSE(s.views.crosshair);
  EXPECT_TRUE(s.views.overlayPores);
  // Unknown keys are ignored (forward compatible within a version).
  EXPECT_NO_THROW(parseSession(R"({"ctvdb-session": 1, "scan": {"path": "x"}, "later": 5})", "f"));
}

TEST(Session, RelativeScanPathsAreTakenFromTheSessionsFolder) {
  Session s;
  s.scan.path = "part.mhd";
  EXPECT_EQ(resolveScanPath(s, "/data/run/a.session"), "/data/run/part.mhd");
  EXPECT_EQ(resolveScanPath(s, "a.session"), "part.mhd");
  s.scan.path = "/abs/part.mhd";
  EXPECT_EQ(resolveScanPath(s, "/data/run/a.session"), "/abs/part.mhd");
}

TEST(Session, BrokenSessionsNameTheFileAndTheProblem) {
  const struct {
    const char* text;
    const char* fragment;
  } cases[] = {
      {"{\"ctvdb-session\": 1, \"scan\": ", "not a valid session"},
      {"[1, 2]", "must be a JSON object"},
      {R"({"scan": {"path": "x"}})", "ctvdb-session: missing"},
      {R"({"ctvdb-session": 2, "scan": {"path": "x"}})", "newer"},
      {R"({"ctvdb-session": "1", "scan": {"path": "x"}})", "ctvdb-session: must be"},
      {R"({"ctvdb-session": 1})", "scan: missing"},
      {R"({"ctvdb-session": 1, "scan": {"path": ""}})", "scan.path"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x", "dims": [1, 2]}})", "scan.dims"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x", "type": "int64"}})", "scan.type"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"mode": "xray"}})", "render.mode"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"step": 0}})", "render.step: must be a number > 0"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"gradient": "fast"}})",
       "render.gradient: must be central, precomputed or sobel"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"atlas_budget_mb": 0}})", "render.atlas_budget_mb"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "render": {"atlas_budget_mb": "big"}})", "render.atlas_budget_mb"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "camera": {"distance": "far"}})", "camera.distance"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "clip": {"min": [1, 2]}})", "clip.min"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf1d": {"points": [[0, 1, 1, 1]]}})", "tf1d.points[0]"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf1d": {"points": [[0.5, 1, 1, 1, 1], [0.2, 1, 1, 1, 1]]}})", "sorted"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d_mode": "iso"})", "tf2d_mode"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d": {"gm": [{"kind": "blob", "x": 0, "y": 0, "w": 1, "h": 1, "rgba": [1, 1, 1, 1]}]}})", "tf2d.gm[0].kind"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d": {"lh": [{"kind": "solid", "x": 0, "y": 0, "w": -1, "h": 1, "rgba": [1, 1, 1, 1]}]}})", "tf2d.lh[0].w"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d": {"fs": [{"kind": "solid", "x": 0, "y": 0, "w": 1, "h": 1, "rgba": [1, 1, 2, 1]}]}})", "[0,1]"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d": {"gm": [{"kind": "solid", "y": 0, "w": 1, "h": 1, "rgba": [1, 1, 1, 1]}]}})", "tf2d.gm[0].x: missing"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "tf2d": {"xx": []}})", "tf2d.xx"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "views": {"layout": "3x3"}})", "views.layout"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "views": {"crosshair": [1, -2, 3]}})", "views.crosshair"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "views": {"colour_by": "age"}})", "views.colour_by"},
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "views": {"windows": {"axial": [5, 5]}}})", "views.windows.axial"},
      // Found by the session fuzzer: a number past a double's range threw out_of_range, uncaught.
      {R"({"ctvdb-session": 1, "scan": {"path": "x"}, "camera": {"distance": 8e99999}})", "not a valid session"},
  };
  for (const auto& c : cases) {
    try {
      parseSession(c.text, "broken.session");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), "broken.session");
      EXPECT_NE(e.problem().find(c.fragment), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(readSession("/nonexistent/x.session"), io::InputError);
}

TEST(Session, AFailedWriteLeavesTheEarlierFile) {
  test::TempDir dir;
  writeSession(dir.file("a.session"), fullSession());
  const std::string before = test::readText(dir.file("a.session"));
  EXPECT_THROW(writeSession(dir.file("missing-folder/a.session"), fullSession()), io::OutputError);
  EXPECT_EQ(test::readText(dir.file("a.session")), before);
}

}  // namespace
}  // namespace ctvdb::panel
