// An independent second opinion: Debian's CTSim (phm2pj, pjrec, ifexport; Kevin Rosenberg's 2D
// CT simulator) projects and reconstructs the same disc, and the two reconstructions agree in
// level and edge position. CTSim is required (.ci/packages): without it the test fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/io/ct_test_support.h"
#include "tests/test_support.h"

using namespace ctvdb;
using namespace ctvdb::test;

namespace {

constexpr int kSize = 64;

using Image = std::vector<std::vector<double>>;  // [row][column]

int run(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

// The CTSim reconstruction of a unit-attenuation disc of radius 0.3 at (0.1, -0.05) in a field
// [-0.5, 0.5]^2 (the empty rectangle sets it): kSize x kSize pixels, row 0 at the top.
Image ctsimDisc(const TempDir& dir) {
  writeText(dir.file("disc.phm"), "ellipse 0.1 -0.05 0.3 0.3 0 1\nrectangle 0 0 0.5 0.5 0 0\n");
  EXPECT_EQ(run("phm2pj " + dir.file("disc.pj") + " 257 360 --phmfile " + dir.file("disc.phm") +
                " --geometry equilinear --focal-length 3 --nray 2"),
            0)
      << "phm2pj (Debian package ctsim) missing?";
  EXPECT_EQ(run("pjrec " + dir.file("disc.pj") + " " + dir.file("disc.if") + " 64 64 --filter abs_bandlimit"), 0);
  EXPECT_EQ(run("ifexport " + dir.file("disc.if") + " " + dir.file("disc.txt") + " --format text"), 0);
  std::istringstream text(readText(dir.file("disc.txt")));
  Image image;
  for (std::string line; std::getline(text, line);) {
    std::istringstream values(line);
    std::vector<double> row;
    for (double v; values >> v;) row.push_back(v);
    if (!row.empty()) image.push_back(row);
  }
  return image;
}

struct DiscMeasures {
  double level, radius, cx, cy;
};

// Level inside r < R - 3, the radius from the area (values summed within R + 4), the centroid.
DiscMeasures measure(const Image& im, const Disc& d) {
  double inside = 0, area = 0, mx = 0, my = 0;
  int count = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double r = std::hypot(x - d.cx, y - d.cy), v = im[y][x];
      if (r < d.radius - 3) {
        inside += v;
        ++count;
      }
      if (r < d.radius + 4) {
        area += v;
        mx += v * x;
        my += v * y;
      }
    }
  return {inside / count, std::sqrt(area / 3.14159265358979), mx / area, my / area};
}

}  // namespace

TEST(CtsimCrossCheck, DiscAgreesInLevelAndEdge) {
  TempDir dir;
  const Image theirs = ctsimDisc(dir);
  ASSERT_EQ(theirs.size(), static_cast<std::size_t>(kSize));
  ASSERT_EQ(theirs[0].size(), static_cast<std::size_t>(kSize));
  // The same disc in pixels: centre (0.1 + 0.5) * 64 - 0.5, row (0.5 + 0.05) * 64 - 0.5; radius 19.2.
  const Disc d{37.9, 34.7, 19.2};
  io::CtScanOptions o = idealScan(360);
  o.window = io::ReconstructionWindow::Ramp;  // CTSim's abs_bandlimit
  const Scan scan = scanDisc(d, o, kSize, 1, 0.5);
  Image ours(kSize, std::vector<double>(kSize));
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      ours[y][x] = (scan.at(x, y, 0) - scan.map.offset) / (scan.aluminium - scan.map.offset);
  const DiscMeasures a = measure(theirs, d), b = measure(ours, d);
  EXPECT_NEAR(a.level, 1.0, 0.01);
  EXPECT_NEAR(b.level, 1.0, 0.01);
  EXPECT_NEAR(a.level, b.level, 0.01);
  EXPECT_NEAR(a.radius, d.radius, 0.25);
  EXPECT_NEAR(b.radius, d.radius, 0.25);
  EXPECT_NEAR(a.radius, b.radius, 0.25);
  EXPECT_NEAR(a.cx, b.cx, 0.2);
  EXPECT_NEAR(a.cy, b.cy, 0.2);
  // Away from the edge the two images agree voxel by voxel.
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (std::abs(std::hypot(x - d.cx, y - d.cy) - d.radius) > 3) {
        EXPECT_NEAR(theirs[y][x], ours[y][x], 0.08) << x << "," << y;  // ramp ripples differ in phase
      }
}
