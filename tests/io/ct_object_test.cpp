// Material path lengths of fan rays through analytic shapes, against exact chords.
#include "io/ct_object.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/io/ct_test_support.h"

using namespace ctvdb;

namespace {

struct Line {
  double sx, sy, dx, dy;
};

Line subRay(const io::FanView& v, const io::FanSubRays& r, int k) {
  const auto kk = static_cast<std::size_t>(k);
  return {v.centreX + v.distance * v.esX, v.centreY + v.distance * v.esY, -r.cosFan[kk] * v.esX + r.sinFan[kk] * v.euX,
          -r.cosFan[kk] * v.esY + r.sinFan[kk] * v.euY};
}

// The exact chord of a line through a circle, and the line's distance from its centre.
double chord(const Line& l, double cx, double cy, double r, double* distance = nullptr) {
  const double p = std::abs((cx - l.sx) * l.dy - (cy - l.sy) * l.dx);
  if (distance) *distance = p;
  return p < r ? 2 * std::sqrt(r * r - p * p) : 0.0;
}

struct Fan {
  io::FanBeamGeometry geometry{{40, 40, 4}, 1.0, io::CtScanOptions{}};
  io::FanSubRays rays = geometry.subRays(3);
};

}  // namespace

// A disc's chords come out within a few hundredths of a voxel (the sampled distance field's
// zero level), and rays that miss it see nothing.
TEST(CtObjectPlane, DiscChordsMatchTheExactLength) {
  const test::Disc d{20.4, 19.1, 13.3};
  const io::CtObjectPlane plane(test::discShapes(d), 0.0);
  Fan fan;
  std::vector<double> aluminium, steel;
  double worst = 0, sum = 0;
  int hits = 0;
  for (int v : {0, 37, 123, 300}) {
    const io::FanView view = fan.geometry.view(v);
    plane.project(view, fan.rays, aluminium, steel);
    for (int k = 0; k < fan.rays.count(); ++k) {
      double p = 0;
      const double exact = chord(subRay(view, fan.rays, k), d.cx, d.cy, d.radius, &p);
      EXPECT_EQ(steel[static_cast<std::size_t>(k)], 0.0);
      if (p > d.radius + 0.5) {
        EXPECT_EQ(aluminium[static_cast<std::size_t>(k)], 0.0);
      }
      if (p > d.radius - 0.5) continue;  // grazing: the chord's slope is steep there
      const double error = std::abs(aluminium[static_cast<std::size_t>(k)] - exact);
      worst = std::max(worst, error);
      sum += error;
      ++hits;
    }
  }
  ASSERT_GT(hits, 100);
  EXPECT_LT(sum / hits, 0.01);
  EXPECT_LT(worst, 0.05);
}

// A steel ring inside the solid: steel is its chord, aluminium the rest.
TEST(CtObjectPlane, SteelInsertInsideTheSolid) {
  const test::Disc d{19.5, 20.2, 14};
  io::CtShapes shapes = test::discShapes(d);
  shapes.insert = [d](const io::phantom::Vec3& p) { return std::abs(std::hypot(p.x - d.cx, p.y - d.cy) - 7.5) - 1.5; };
  const io::CtObjectPlane plane(shapes, 0.0);
  Fan fan;
  const io::FanView view = fan.geometry.view(50);
  std::vector<double> aluminium, steel;
  plane.project(view, fan.rays, aluminium, steel);
  for (int k = 0; k < fan.rays.count(); ++k) {
    const Line l = subRay(view, fan.rays, k);
    double p = 0;
    const double solid = chord(l, d.cx, d.cy, d.radius, &p);
    if (std::abs(p - 6) < 0.5 || std::abs(p - 9) < 0.5 || std::abs(p - d.radius) < 0.5) continue;
    const double ring = chord(l, d.cx, d.cy, 9) - chord(l, d.cx, d.cy, 6);
    EXPECT_NEAR(steel[static_cast<std::size_t>(k)], ring, 0.05) << k;
    EXPECT_NEAR(aluminium[static_cast<std::size_t>(k)], solid - ring, 0.05) << k;
  }
}

// Pores are exact chords; two overlapping pores of one group count their union once.
TEST(CtObjectPlane, PoresAreExactChordsOfTheirUnion) {
  const test::Disc d{20, 20, 15};
  io::CtShapes shapes = test::discShapes(d);
  io::PhantomPore a, b;
  a.group = b.group = 1;
  a.center = {17, 20, 0};
  a.radii = {4, 4, 4};
  b.center = {22, 21, 1};  // cut by the plane z = 0 as a circle of radius sqrt(15)
  b.radii = {4, 4, 4};
  shapes.pores = {a, b};
  const io::CtObjectPlane with(shapes, 0.0), without(test::discShapes(d), 0.0);
  Fan fan;
  const io::FanView view = fan.geometry.view(90);
  std::vector<double> al, st, bare, st2;
  with.project(view, fan.rays, al, st);
  without.project(view, fan.rays, bare, st2);
  int crossed = 0;
  for (int k = 0; k < fan.rays.count(); ++k) {
    const Line l = subRay(view, fan.rays, k);
    // The union of two chords on the line: lengths and the overlap from the chords' ends.
    const auto ends = [&](double cx, double cy, double r) {
      const double t = (cx - l.sx) * l.dx + (cy - l.sy) * l.dy, h = chord(l, cx, cy, r) / 2;
      return std::pair{t - h, t + h};
    };
    const auto [a0, a1] = ends(17, 20, 4);
    const auto [b0, b1] = ends(22, 21, std::sqrt(15.0));
    const double la = a1 - a0, lb = b1 - b0;
    const double overlap = (la > 0 && lb > 0) ? std::max(0.0, std::min(a1, b1) - std::max(a0, b0)) : 0.0;
    const double pores = std::max(0.0, la) + std::max(0.0, lb) - overlap;
    crossed += pores > 0;
    EXPECT_NEAR(al[static_cast<std::size_t>(k)], std::max(0.0, bare[static_cast<std::size_t>(k)] - pores), 1e-9) << k;
  }
  EXPECT_GT(crossed, 20);
}
