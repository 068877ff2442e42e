// Pore shape measures (sparse/pore_shape.h) on analytic solids rasterised with accurate partial
// volume (6^3 sub-samples per voxel): spheres, axis-aligned and rotated ellipsoids, boxes, and
// anisotropic spacing, against their exact axes, Feret diameters, surface areas (ellipsoids by
// quadrature), sphericities and extents; the degenerate windows; thread independence.
#include "sparse/pore_shape.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>

using namespace ctvdb::sparse;

namespace {

using Vec = std::array<double, 3>;
using Size = std::array<std::int64_t, 3>;

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// A rotation by angle about a unit axis (Rodrigues); angle 0 is the identity.
struct Rotation {
  Vec axis{0, 0, 1};
  double angle = 0;
  Vec apply(const Vec& p, double sign = 1) const {
    const double c = std::cos(sign * angle), s = std::sin(sign * angle), d = dot(axis, p);
    const Vec x{axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2], axis[0] * p[1] - axis[1] * p[0]};
    Vec r;
    for (int i = 0; i < 3; ++i) r[i] = p[i] * c + x[i] * s + axis[i] * d * (1 - c);
    return r;
  }
};
const Rotation kTilted{{0.267261241912424, 0.534522483824849, 0.801783725737273}, 40 * M_PI / 180};

// A solid of half-extents `half` (semi-axes or half-sides, world units) in its own frame, turned
// by `rotation`, in a window with 3 voxels of margin, centred off the voxel grid.
struct Solid {
  Vec half;
  Rotation rotation;
  bool box = false;
  bool contains(const Vec& q) const {  // q in the solid's own frame
    if (box) return std::abs(q[0]) < half[0] && std::abs(q[1]) < half[1] && std::abs(q[2]) < half[2];
    double s = 0;
    for (int a = 0; a < 3; ++a) s += (q[a] / half[a]) * (q[a] / half[a]);
    return s < 1;
  }
  // The extent of the turned solid along world axis a.
  double extent(int a) const {
    double s = 0;
    for (int j = 0; j < 3; ++j) {
      Vec e{};
      e[j] = half[j];
      const double c = rotation.apply(e)[a];
      s += box ? std::abs(c) : c * c;
    }
    return 2 * (box ? s : std::sqrt(s));
  }
};

PoreWindow rasterise(const Solid& solid, const Vec& spacing, int sub = 6) {
  PoreWindow w;
  w.spacing = spacing;
  w.origin = {100, -20, 7};  // anywhere: the measures do not depend on it
  Vec centre;
  const Vec offset{0.31, -0.17, 0.23};
  for (int a = 0; a < 3; ++a) {
    w.size[a] = static_cast<std::int64_t>(std::ceil(solid.extent(a) / spacing[a])) + 7;
    centre[a] = ((w.size[a] - 1) / 2.0 + offset[a]) * spacing[a];
  }
  w.gasFraction.resize(w.size[0] * w.size[1] * w.size[2]);
  std::size_t n = 0;
  for (int z = 0; z < w.size[2]; ++z)
    for (int y = 0; y < w.size[1]; ++y)
      for (int x = 0; x < w.size[0]; ++x, ++n) {
        int inside = 0;
        for (int k = 0; k < sub; ++k)
          for (int j = 0; j < sub; ++j)
            for (int i = 0; i < sub; ++i) {
              const Vec p{(x - 0.5 + (i + 0.5) / sub) * spacing[0] - centre[0], (y - 0.5 + (j + 0.5) / sub) * spacing[1] - centre[1],
                          (z - 0.5 + (k + 0.5) / sub) * spacing[2] - centre[2]};
              inside += solid.contains(solid.rotation.apply(p, -1));
            }
        w.gasFraction[n] = static_cast<float>(inside) / (sub * sub * sub);
      }
  w.mask.resize(w.gasFraction.size());
  for (std::size_t i = 0; i < w.mask.size(); ++i) w.mask[i] = w.gasFraction[i] > 0.5f;
  return w;
}

// The caller's partial-volume volume: the sum of the gas fractions.
double volumeOf(const PoreWindow& w) {
  return std::accumulate(w.gasFraction.begin(), w.gasFraction.end(), 0.0) * w.spacing[0] * w.spacing[1] * w.spacing[2];
}

// The surface area of an ellipsoid by the midpoint rule in (theta, phi).
double ellipsoidArea(const Vec& s) {
  const int n = 600;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * M_PI / n, st = std::sin(t), ct = std::cos(t);
    for (int j = 0; j < 2 * n; ++j) {
      const double p = (j + 0.5) * M_PI / n, sp = std::sin(p), cp = std::cos(p);
      const double a = s[1] * s[2] * st * cp, b = s[0] * s[2] * st * sp, c = s[0] * s[1] * ct;
      area += st * std::sqrt(a * a + b * b + c * c);
    }
  }
  return area * (M_PI / n) * (M_PI / n);
}

double wadell(double volume, double area) { return std::cbrt(M_PI) * std::pow(6 * volume, 2.0 / 3.0) / area; }

#define EXPECT_RELATIVE(measured, truth, tolerance) \
  EXPECT_NEAR((measured) / (truth), 1.0, tolerance) << #measured << " = " << (measured) << ", truth " << (truth)

// Every measure of an ellipsoid within 3 %, its major axis within 3 degrees, its extents within
// half a voxel.
void expectEllipsoid(const Vec& semi, const Rotation& rotation, const Vec& spacing) {
  SCOPED_TRACE("semi-axes " + std::to_string(semi[0]) + " " + std::to_string(semi[1]) + " " + std::to_string(semi[2]));
  const Solid solid{semi, rotation};
  const PoreWindow w = rasterise(solid, spacing);
  const PoreShape s = measurePoreShape(w, volumeOf(w));
  const double area = ellipsoidArea(semi), volume = 4 * M_PI / 3 * semi[0] * semi[1] * semi[2];
  EXPECT_RELATIVE(s.surfaceArea, area, 0.03);
  EXPECT_RELATIVE(s.sphericity, wadell(volume, area), 0.03);
  EXPECT_RELATIVE(s.compactness, 36 * M_PI * volume * volume / (area * area * area), 0.09);
  EXPECT_RELATIVE(s.feretMax, 2 * semi[0], 0.03);
  EXPECT_RELATIVE(s.feretMin, 2 * semi[2], 0.03);
  EXPECT_RELATIVE(s.majorLength, 2 * semi[0], 0.03);
  EXPECT_RELATIVE(s.middleLength, 2 * semi[1], 0.03);
  EXPECT_RELATIVE(s.minorLength, 2 * semi[2], 0.03);
  EXPECT_RELATIVE(s.elongation, semi[0] / semi[1], 0.03);
  EXPECT_RELATIVE(s.flatness, semi[1] / semi[2], 0.03);
  EXPECT_NEAR(dot(s.majorAxis, s.majorAxis), 1.0, 1e-9);
  if (semi[0] > semi[1] * 1.1) {
    const Vec major = rotation.apply({1, 0, 0});
    EXPECT_GT(std::abs(dot(s.majorAxis, major)), std::cos(3 * M_PI / 180));
    int largest = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(s.majorAxis[a]) > std::abs(s.majorAxis[largest])) largest = a;
    EXPECT_GT(s.majorAxis[largest], 0.0);
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.projectedSize[a], solid.extent(a), 0.5 * spacing[a]) << "axis " << a;
}

TEST(PoreShape, Spheres) {
  for (double r : {4.0, 6.0, 10.0}) expectEllipsoid({r, r, r}, {}, {1, 1, 1});
}

TEST(PoreShape, AxisAlignedEllipsoids) {
  expectEllipsoid({10, 6, 4}, {}, {1, 1, 1});
  expectEllipsoid({8, 5, 4}, {}, {1, 1, 1});
}

TEST(PoreShape, RotatedEllipsoid) {
  expectEllipsoid({10, 6, 4}, kTilted, {1, 1, 1});
  expectEllipsoid({8, 5, 4}, Rotation{{0, 0, 1}, 30 * M_PI / 180}, {1, 1, 1});
}

// World units throughout: a sphere of radius 8 on voxels of 1 x 1 x 2, and a turned ellipsoid
// on 0.5 x 0.5 x 0.8.
TEST(PoreShape, AnisotropicSpacing) {
  expectEllipsoid({8, 8, 8}, {}, {1, 1, 2});
  expectEllipsoid({6, 4, 3.2}, kTilted, {0.5, 0.5, 0.8});
}

// A box of half-sides >= 4 voxels. Its flat faces give the width and the extents; the
// iso-surface rounds its edges and corners: at an edge the partial volume is the product of two
// ramps, and the 0.5 surface cuts about 0.3 voxel of width off per unit of edge length (here
// ~0.4 with the mesh's facets); at a corner it is 1/8, so the corner sits 0.29 voxel deep on
// each axis and the space diagonal comes out 1-1.5 voxel short. And a sharp face's partial
// volume does not ramp between voxel centres, so any interpolant misplaces its 0.5 crossing by
// up to ~0.14 voxel, by the face's sub-voxel position: the width is within 0.3 voxel.
TEST(PoreShape, Box) {
  for (const Rotation& r : {Rotation{}, kTilted}) {
    SCOPED_TRACE("rotation " + std::to_string(r.angle));
    const Vec half{7.3, 5.6, 4.3};
    const Solid solid{half, r, true};
    const PoreWindow w = rasterise(solid, {1, 1, 1});
    const PoreShape s = measurePoreShape(w, volumeOf(w));
    const double diagonal = 2 * std::sqrt(dot(half, half)), edges = 8 * (half[0] + half[1] + half[2]);
    const double area = 8 * (half[0] * half[1] + half[1] * half[2] + half[0] * half[2]);
    EXPECT_LT(s.feretMax, diagonal);
    EXPECT_GT(s.feretMax, diagonal - 1.5);
    EXPECT_NEAR(s.feretMin, 2 * half[2], 0.3);
    EXPECT_LT(s.surfaceArea, area);
    EXPECT_GT(s.surfaceArea, area - 0.5 * edges);
    // A box of side L has variance L^2 / 12, the equivalent ellipsoid's axis sqrt(5/3) L.
    EXPECT_RELATIVE(s.majorLength, 2 * half[0] * std::sqrt(5.0 / 3.0), 0.03);
    EXPECT_RELATIVE(s.middleLength, 2 * half[1] * std::sqrt(5.0 / 3.0), 0.03);
    EXPECT_RELATIVE(s.minorLength, 2 * half[2] * std::sqrt(5.0 / 3.0), 0.03);
    EXPECT_GT(std::abs(dot(s.majorAxis, r.apply({1, 0, 0}))), std::cos(2 * M_PI / 180));
    if (r.angle == 0) {
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.projectedSize[a], 2 * half[a], 0.5);
    }
  }
}

PoreWindow emptyWindow(Size size) {
  PoreWindow w;
  w.size = size;
  w.gasFraction.assign(size[0] * size[1] * size[2], 0.0f);
  w.mask.assign(w.gasFraction.size(), 0);
  return w;
}

void expectFinite(const PoreShape& s) {
  const double values[] = {s.surfaceArea, s.sphericity, s.compactness, s.feretMax, s.feretMin, s.majorLength, s.middleLength,
                           s.minorLength, s.majorAxis[0], s.majorAxis[1], s.majorAxis[2], s.elongation, s.flatness,
                           s.projectedSize[0], s.projectedSize[1], s.projectedSize[2]};
  for (double v : values) EXPECT_TRUE(std::isfinite(v)) << v;
  EXPECT_GE(s.sphericity, 0.0);
  EXPECT_LE(s.sphericity, 1.0);
  EXPECT_LE(s.compactness, 1.0);
  EXPECT_LE(s.feretMin, s.feretMax);
}

TEST(PoreShape, OneVoxelPore) {
  PoreWindow w = emptyWindow({5, 5, 5});
  w.gasFraction[62] = 0.9f, w.mask[62] = 1;  // (2, 2, 2)
  const PoreShape s = measurePoreShape(w, 0.9);
  expectFinite(s);
  EXPECT_GT(s.surfaceArea, 0.0);
  EXPECT_GT(s.sphericity, 0.0);
  EXPECT_GT(s.feretMax, 0.0);
  // Only the voxel's own variance 1/12 per axis: 2 sqrt(5/12) along all three.
  EXPECT_NEAR(s.majorLength, 2 * std::sqrt(5.0 / 12.0), 1e-9);
  EXPECT_NEAR(s.minorLength, 2 * std::sqrt(5.0 / 12.0), 1e-9);
  EXPECT_NEAR(s.elongation, 1.0, 1e-9);
  EXPECT_NEAR(s.flatness, 1.0, 1e-9);
  EXPECT_NEAR(dot(s.majorAxis, s.majorAxis), 1.0, 1e-9);
}

TEST(PoreShape, TwoVoxelPoreLiesAlongItsPair) {
  PoreWindow w = emptyWindow({5, 6, 5});
  for (int y : {2, 3}) w.gasFraction[2 + 5 * (y + 6 * 2)] = 1.0f, w.mask[2 + 5 * (y + 6 * 2)] = 1;
  const PoreShape s = measurePoreShape(w, 2.0);
  expectFinite(s);
  EXPECT_NEAR(s.majorAxis[1], 1.0, 1e-9);
  // Variance along y: 1/4 between the centres + 1/12 within: 2 sqrt(5/3).
  EXPECT_NEAR(s.majorLength, 2 * std::sqrt(5.0 / 3.0), 1e-9);
  EXPECT_GT(s.elongation, 1.5);
  EXPECT_GT(s.projectedSize[1], s.projectedSize[0]);
  EXPECT_GT(s.feretMax, s.feretMin);
}

// Gas up to the box faces: the outside reads as material, so the surface closes half a voxel
// beyond the last voxel centres and the extents are the window's (to the edges' overshoot).
TEST(PoreShape, GasAtTheBoxFacesIsClosedThere) {
  PoreWindow w = emptyWindow({6, 5, 4});
  std::fill(w.gasFraction.begin(), w.gasFraction.end(), 1.0f);
  std::fill(w.mask.begin(), w.mask.end(), 1);
  w.spacing = {1, 1, 2};
  const PoreShape s = measurePoreShape(w, 6 * 5 * 4 * 2);
  expectFinite(s);
  EXPECT_NEAR(s.projectedSize[0], 6.0, 0.25);
  EXPECT_NEAR(s.projectedSize[1], 5.0, 0.25);
  EXPECT_NEAR(s.projectedSize[2], 8.0, 0.25);
  const double boxArea = 2 * (6 * 5 + 5 * 8 + 6 * 8), edges = 4 * (6 + 5 + 8);
  EXPECT_LT(s.surfaceArea, boxArea);
  EXPECT_GT(s.surfaceArea, boxArea - 0.5 * edges);

  // Half a sphere cut by the window's x = 0 face: closed by a flat cap of the cut's area.
  const PoreWindow whole = rasterise(Solid{{6, 6, 6}, {}}, {1, 1, 1});
  PoreWindow cut = whole;
  const std::int64_t keep = whole.size[0] / 2;
  cut.size[0] = whole.size[0] - keep;
  cut.gasFraction.clear();
  for (std::int64_t z = 0; z < whole.size[2]; ++z)
    for (std::int64_t y = 0; y < whole.size[1]; ++y)
      for (std::int64_t x = keep; x < whole.size[0]; ++x) cut.gasFraction.push_back(whole.gasFraction[x + whole.size[0] * (y + whole.size[1] * z)]);
  cut.mask.assign(cut.gasFraction.size(), 0);
  const PoreShape h = measurePoreShape(cut, volumeOf(cut));
  expectFinite(h);
  // The cap is the voxel faces at x = keep - 0.5, d from the centre: the zone 2 pi r (r + d)
  // and the disc pi (r^2 - d^2), less what the rounded rim cuts off (as at a box's edges).
  const double d = ((whole.size[0] - 1) / 2.0 + 0.31) - (keep - 0.5);
  const double capped = 2 * M_PI * 6 * (6 + d) + M_PI * (36 - d * d), rim = 2 * M_PI * std::sqrt(36 - d * d);
  EXPECT_LT(h.surfaceArea, capped);
  EXPECT_GT(h.surfaceArea, capped - 0.5 * rim);
}

TEST(PoreShape, EmptyWindowsAreAllZero) {
  for (const Size& size : {Size{4, 4, 4}, Size{0, 0, 0}}) {
    const PoreShape s = measurePoreShape(emptyWindow(size), 0.0);
    expectFinite(s);
    EXPECT_EQ(s.surfaceArea, 0.0);
    EXPECT_EQ(s.sphericity, 0.0);
    EXPECT_EQ(s.feretMax, 0.0);
    EXPECT_EQ(s.majorLength, 0.0);
    EXPECT_EQ(s.projectedSize[2], 0.0);
  }
  // Gas everywhere below 0.5: no surface, but the moments still give axes.
  PoreWindow faint = emptyWindow({5, 5, 5});
  faint.gasFraction[62] = 0.3f;
  const PoreShape s = measurePoreShape(faint, 0.3);
  expectFinite(s);
  EXPECT_EQ(s.surfaceArea, 0.0);
  EXPECT_EQ(s.sphericity, 0.0);
  EXPECT_GT(s.majorLength, 0.0);
}

// Out-of-range and NaN gas fractions measure as their clamped values.
TEST(PoreShape, ValuesOutsideTheUnitRangeAreClamped) {
  PoreWindow w = emptyWindow({6, 6, 6}), clamped = w;
  for (std::int64_t i : {86, 87, 92, 93}) w.gasFraction[i] = 1.7f, clamped.gasFraction[i] = 1.0f;
  w.gasFraction[0] = -0.4f, w.gasFraction[5] = std::nanf("");
  const PoreShape a = measurePoreShape(w, 4.0), b = measurePoreShape(clamped, 4.0);
  expectFinite(a);
  EXPECT_GT(a.surfaceArea, 0.0);
  EXPECT_EQ(a.surfaceArea, b.surfaceArea);
  EXPECT_EQ(a.majorLength, b.majorLength);
  EXPECT_EQ(a.feretMin, b.feretMin);
}

TEST(PoreShape, MismatchedWindowThrows) {
  PoreWindow w = emptyWindow({4, 4, 4});
  w.gasFraction.pop_back();
  EXPECT_THROW(measurePoreShape(w, 1.0), std::invalid_argument);
}

bool identical(const PoreShape& a, const PoreShape& b) { return std::memcmp(&a, &b, sizeof(PoreShape)) == 0; }

TEST(PoreShape, DeterministicForAnyThreadCount) {
  const PoreWindow w = rasterise(Solid{{10, 6, 4}, kTilted}, {1, 1, 1.5});
  const PoreShape reference = measurePoreShape(w, volumeOf(w));
  EXPECT_TRUE(identical(reference, measurePoreShape(w, volumeOf(w))));
  for (int threads : {1, 2, 5}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    EXPECT_TRUE(identical(reference, measurePoreShape(w, volumeOf(w)))) << threads << " threads";
  }
}

}  // namespace
