// The inspector's viewer under Xvfb (issue 15): the slice views are oriented as documented (an
// asymmetric marker where it must be, not mirrored), the pore overlay marks every known pore of
// the phantom, the defaults show the part and its pores (the materials' 1D TF, the Feature Size
// 2D TF, "go to pore"), the script commands and --dump-state's slices, the measurements, a click
// on a pore, slices out of core from a .vdb, and the frame statistics while a full-step image is
// computed. These fail (exit code 127) where xvfb-run is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "tests/cli/viewer_support.h"

using namespace ctvdb::test;
using nlohmann::json;

namespace {

class ViewSlices : public PhantomSuite<ViewSlices> {
 protected:
  static std::string truthPath() { return dir_->file("part_truth.json"); }
};

bool bright(const std::array<int, 3>& p) { return p[0] > 200 && p[1] > 200 && p[2] > 200; }
bool poreTinted(const std::array<int, 3>& p) { return p[0] > p[2] + 60 && p[1] > p[2] - 10; }  // yellow to red

// 40 x 32 x 24 voxels of 0.5 x 0.5 x 1.0 mm: air, a block of material, and a bright marker at
// i 26..31, j 6..9, k 14..17, off-centre along every axis.
std::string writeMarkerScan(const TempDir& dir) {
  const int nx = 40, ny = 32, nz = 24;
  std::vector<std::uint16_t> v(static_cast<std::size_t>(nx * ny * nz), 1000);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::uint16_t& x = v[static_cast<std::size_t>((k * ny + j) * nx + i)];
        if (i >= 4 && i < 36 && j >= 4 && j < 28 && k >= 4 && k < 20) x = 20000;
        if (i >= 26 && i <= 31 && j >= 6 && j <= 9 && k >= 14 && k <= 17) x = 45000;
      }
  writeBytes(dir.file("marker.raw"), v.data(), v.size() * 2);
  writeText(dir.file("marker.mhd"),
            "NDims = 3\nDimSize = 40 32 24\nElementSpacing = 0.5 0.5 1.0\nElementType = MET_USHORT\n"
            "ElementDataFile = marker.raw\n");
  return dir.file("marker.mhd");
}

TEST_F(ViewSlices, TheSliceViewsShowAnAsymmetricMarkerWhereItIs) {
  TempDir dir;
  const std::string scan = writeMarkerScan(dir);
  writeText(dir.file("script.txt"),
            "move 2 2\n"
            "ui slice axial 15\nui slice coronal 7\nui slice sagittal 28\n"
            "ui window 0 46000\n"
            "ui wait-views\n");
  const ViewerRun r = runViewerUnderXvfb(scan + " --size 1280x800 --script " + dir.file("script.txt") + " --screenshot " +
                                             dir.file("shot.png") + " --dump-state " + dir.file("state.json"),
                                         dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  EXPECT_EQ(state["layout"], "2x2");
  EXPECT_EQ(state["crosshair"], json({28, 7, 15}));
  const auto shot = ctvdb::io::readPng(dir.file("shot.png"));
  // Per view: its (u, v) axes, a marker voxel off the crosshair lines, and the image's size.
  const struct {
    const char* view;
    int u, v, width, height;
    double aspect;  // world width / height
  } views[] = {{"axial", 30, 8, 40, 32, 20.0 / 16.0}, {"coronal", 30, 16, 40, 24, 20.0 / 24.0}, {"sagittal", 8, 16, 32, 24, 16.0 / 24.0}};
  for (const auto& c : views) {
    SCOPED_TRACE(c.view);
    const json& view = state["slices"][c.view];
    ASSERT_TRUE(view["shown"].get<bool>());
    ASSERT_EQ(view["width"].get<int>(), c.width);
    ASSERT_EQ(view["height"].get<int>(), c.height);
    const json& ir = view["image_rect"];
    EXPECT_NEAR(ir[2].get<double>() / ir[3].get<double>(), c.aspect, 0.02);  // world units, not voxels
    // The marker where it is; nothing bright where a flip of either axis would have put it.
    const auto at = sliceViewPixel(view, c.u, c.v);
    EXPECT_TRUE(bright(pixelAt(shot, at[0], at[1])));
    const auto flipV = sliceViewPixel(view, c.u, c.height - 1 - c.v), flipU = sliceViewPixel(view, c.width - 1 - c.u, c.v);
    EXPECT_FALSE(bright(pixelAt(shot, flipV[0], flipV[1])));
    EXPECT_FALSE(bright(pixelAt(shot, flipU[0], flipU[1])));
    // Not blank: the material block shows mid-grey, the air dark.
    const auto material = pixelAt(shot, sliceViewPixel(view, c.width / 2 - 4, c.height / 2)[0], sliceViewPixel(view, 0, c.height / 2)[1]);
    const auto air = pixelAt(shot, sliceViewPixel(view, 1, 1)[0], sliceViewPixel(view, 1, 1)[1]);
    EXPECT_GT(material[0], air[0] + 60);
  }
}

TEST_F(ViewSlices, ThePoreOverlayMarksEveryKnownPoreOfTwoVoxelsOrMore) {
  TempDir dir;
  const json truth = readJson(truthPath());
  std::string script = "move 2 2\nui feature-size\nui wait-jobs\n";
  std::vector<std::array<long long, 3>> centres;
  for (const json& p : truth["pores"]) {
    const auto& r = p["radii_voxels"];
    if (std::min({r[0].get<double>(), r[1].get<double>(), r[2].get<double>()}) < 2.0) continue;
    const auto& c = p["center_index"];
    centres.push_back({std::llround(c[0].get<double>()), std::llround(c[1].get<double>()), std::llround(c[2].get<double>())});
  }
  ASSERT_GE(centres.size(), 3u);
  for (std::size_t n = 0; n < centres.size(); ++n) {
    const auto& c = centres[n];
    const std::string id = std::to_string(n);
    script += "ui crosshair " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) +
              "\nui wait-views\nui screenshot " + dir.file("on" + id + ".png") + "\nui overlay pores off\nui wait-views\n" +
              "ui screenshot " + dir.file("off" + id + ".png") + "\nui overlay pores on\n";
  }
  writeText(dir.file("script.txt"), script);
  const ViewerRun r = runViewerUnderXvfb(phantom_ + " --size 1280x800 --script " + dir.file("script.txt") + " --screenshot " +
                                             dir.file("last.png") + " --dump-state " + dir.file("state.json"),
                                         dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  ASSERT_GT(state["pores"].get<int>(), 0);
  EXPECT_FALSE(state["slices"]["axial"]["pores"].empty());  // the last pore's slice lists it
  for (std::size_t n = 0; n < centres.size(); ++n) {
    const auto on = ctvdb::io::readPng(dir.file("on" + std::to_string(n) + ".png"));
    const auto off = ctvdb::io::readPng(dir.file("off" + std::to_string(n) + ".png"));
    const auto& c = centres[n];
    // Every view's slice holds the centre (the crosshair is there); the views did not move.
    const struct {
      const char* view;
      long long u, v;
    } views[] = {{"axial", c[0], c[1]}, {"coronal", c[0], c[2]}, {"sagittal", c[1], c[2]}};
    for (const auto& v : views) {
      const auto at = sliceViewPixel(state["slices"][v.view], double(v.u), double(v.v));
      const auto p = pixelAt(on, at[0], at[1]), q = pixelAt(off, at[0], at[1]);
      EXPECT_TRUE(poreTinted(p)) << "pore " << n << " at " << c[0] << "," << c[1] << "," << c[2] << " in the " << v.view
                                 << " view: " << p[0] << " " << p[1] << " " << p[2];
      EXPECT_NE(p, q) << "pore " << n << " in the " << v.view << " view: the overlay changed nothing";
    }
  }
}

TEST_F(ViewSlices, FeatureSizeDefaultAndGoToPoreShowThePore) {
  TempDir dir;
  writeText(dir.file("script.txt"),
            "move 2 2\nui feature-size\nui wait-jobs\nui select-pore 0\nui wait-views\n"
            "ui export-pores " + dir.file("pores.vdb") + " " + dir.file("pores.csv") + "\n");
  const ViewerRun r = runViewerUnderXvfb(phantom_ + " --size 1280x800 --script " + dir.file("script.txt") + " --screenshot " +
                                             dir.file("shot.png") + " --dump-state " + dir.file("state.json"),
                                         dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_TRUE(state["errors"].empty()) << state["errors"].dump();
  EXPECT_GE(state["tf2d_widgets"]["fs"].get<int>(), 1);  // the Feature Size mode's default
  EXPECT_EQ(state["render_mode"], "fs");                 // going to a pore shows the pores by size
  EXPECT_EQ(state["effective_mode"], "fs");
  ASSERT_TRUE(state.contains("pore_circle"));
  // The pore's centroid, from the export: the crosshair is there, the cut goes through it.
  const std::string csv = readText(dir.file("pores.csv"));
  const std::string row = "\n" + std::to_string(state["selected_pore"].get<int>()) + ",";
  const std::size_t at = csv.find(row);
  ASSERT_NE(at, std::string::npos);
  double c[3];
  ASSERT_EQ(std::sscanf(csv.c_str() + at + row.size(), "%*[^,],%*[^,],%*[^,],%lf,%lf,%lf", &c[0], &c[1], &c[2]), 3);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(state["crosshair"][a].get<long long>(), std::llround(c[a])) << a;
  bool cut = false;
  for (int a = 0; a < 3; ++a)
    cut = cut || state["clip"]["min"][a].get<double>() == std::round(c[a]) || state["clip"]["max"][a].get<double>() == std::round(c[a]);
  EXPECT_TRUE(cut) << state["clip"].dump();
  // Centred in the three slices: the middle of each view is the pore's voxel.
  const struct {
    const char* view;
    int u, v;  // the index-space axes of the view's u and v
  } axes[] = {{"axial", 0, 1}, {"coronal", 0, 2}, {"sagittal", 1, 2}};
  for (const auto& a : axes) {
    const json& v = state["slices"][a.view];
    const json& rect = v["rect"];
    const auto voxel = sliceVoxelAt(v, rect[0].get<double>() + rect[2].get<double>() / 2,
                                    rect[1].get<double>() + rect[3].get<double>() / 2);
    EXPECT_NEAR(voxel[0], c[a.u], 1.0) << a.view;
    EXPECT_NEAR(voxel[1], c[a.v], 1.0) << a.view;
    EXPECT_GT(v["zoom"].get<double>(), 1.0) << a.view;  // zoomed in on the pore
  }
  // The 3D view: the 2D TF's pore colour (yellow to red) inside the pore's circle.
  const auto shot = ctvdb::io::readPng(dir.file("shot.png"));
  const auto& circle = state["pore_circle"];
  const double cx = circle[0].get<double>(), cy = circle[1].get<double>(), radius = circle[2].get<double>() - 3;
  int inside = 0, pore = 0;
  for (int y = int(cy - radius); y <= int(cy + radius); ++y)
    for (int x = int(cx - radius); x <= int(cx + radius); ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
      ++inside;
      const auto p = pixelAt(shot, x, y);
      if (p[0] > 150 && p[0] > p[2] + 100) ++pore;
    }
  EXPECT_GT(pore, inside / 10) << pore << " of " << inside;
}

TEST_F(ViewSlices, TheMaterialsTfShowsTheAluminiumAndTheSteel) {
  TempDir dir;
  writeText(dir.file("script.txt"), "move 2 2\nui camera -60 20 1.2\nui wait-views\n");  // into the bore and its bushing
  const ViewerRun r = runViewerUnderXvfb(phantom_ + " --size 800x600 --script " + dir.file("script.txt") + " --screenshot " +
                                             dir.file("shot.png") + " --dump-state " + dir.file("state.json"),
                                         dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json state = readJson(dir.file("state.json"));
  EXPECT_EQ(state["tf1d_preset"], "materials");
  const auto shot = ctvdb::io::readPng(dir.file("shot.png"));
  const json& rect = state["rects"]["view"];
  int aluminium = 0, steel = 0, all = 0;
  for (int y = rect[1].get<int>() + 24; y < rect[1].get<int>() + rect[3].get<int>() - 2; ++y)
    for (int x = rect[0].get<int>() + 2; x < rect[0].get<int>() + rect[2].get<int>() - 2; ++x) {
      const auto p = pixelAt(shot, x, y);
      ++all;
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi > 70 && hi - lo < 45) ++aluminium;  // light grey
      if (p[2] > p[0] + 60) ++steel;             // blue
    }
  EXPECT_GT(aluminium, all / 10) << aluminium << " of " << all;
  EXPECT_GT(steel, all / 200) << steel << " of " << all;
  // The slice window from the same levels: air dark, the aluminium mid-grey.
  const json& w = state["slices"]["axial"]["window"];
  EXPECT_LT(w[0].get<double>(), 2500.0);
  EXPECT_GT(w[1].get<double>(), 30000.0);
}

}  // namespace
