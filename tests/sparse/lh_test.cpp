// Mirrored LH values: a blurred two-material sphere (homogeneous voxels, both sides of the
// boundary), scans that never become homogeneous, a constant scan, a one-voxel-thick scan, thread
// count independence, and the .vdb export.
#include "sparse/lh.h"

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/trilinear_sampler.h"
#include "sparse/volume_grid.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

constexpr double kInside = 40000, kOutside = 2000;

struct Scan {
  io::ScanInfo info;
  std::vector<std::uint16_t> v;
  double at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    x = std::clamp<std::int64_t>(x, 0, info.dims[0] - 1);
    y = std::clamp<std::int64_t>(y, 0, info.dims[1] - 1);
    z = std::clamp<std::int64_t>(z, 0, info.dims[2] - 1);
    return v[(z * info.dims[1] + y) * info.dims[0] + x];
  }
  double gradient(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const double gx = (at(x + 1, y, z) - at(x - 1, y, z)) / (2 * info.spacing[0]);
    const double gy = (at(x, y + 1, z) - at(x, y - 1, z)) / (2 * info.spacing[1]);
    const double gz = (at(x, y, z + 1) - at(x, y, z - 1)) / (2 * info.spacing[2]);
    return std::sqrt(gx * gx + gy * gy + gz * gz);
  }
  sparse::Volume volume() const {
    io::MemorySource<std::uint16_t> source(info, v);
    return sparse::ingest(source);
  }
};

template <typename F>
Scan makeScan(std::array<std::int64_t, 3> dims, F&& value) {
  Scan s;
  s.info.dims = dims;
  s.info.type = io::VoxelType::UInt16;
  s.v.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) s.v[i++] = static_cast<std::uint16_t>(std::lround(value(x, y, z)));
  return s;
}

// A sphere of 40000 in 2000, its edge blurred by a Gaussian of sigma voxels.
constexpr double kRadius = 13.0, kSigma = 1.2;
double sphereDistance(std::int64_t x, std::int64_t y, std::int64_t z) {
  const double dx = x - 23.3, dy = y - 24.1, dz = z - 22.7;
  return std::sqrt(dx * dx + dy * dy + dz * dz) - kRadius;
}
Scan spherePhantom() {
  return makeScan({48, 48, 48}, [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return kOutside + (kInside - kOutside) * 0.5 * std::erfc(sphereDistance(x, y, z) / (kSigma * std::sqrt(2.0)));
  });
}

template <typename F>
void forEachVoxel(const io::ScanInfo& info, F&& f) {
  for (std::int64_t z = 0; z < info.dims[2]; ++z)
    for (std::int64_t y = 0; y < info.dims[1]; ++y)
      for (std::int64_t x = 0; x < info.dims[0]; ++x) f(x, y, z);
}

std::uint64_t histogramSum(const sparse::LhVolume& lh) {
  return std::accumulate(lh.histogram().begin(), lh.histogram().end(), std::uint64_t(0));
}

// Every output finite and in the scan's range; the histogram counts every voxel in the bins of its values.
void expectSane(const Scan& s, const sparse::Volume& volume, const sparse::LhVolume& lh) {
  const double vmin = volume.info().minValue, vmax = volume.info().maxValue;
  std::vector<std::uint64_t> bins(65536, 0);
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double f = lh.first(x, y, z), g = lh.second(x, y, z);
    ASSERT_TRUE(std::isfinite(f) && std::isfinite(g));
    ASSERT_GE(f, vmin);
    ASSERT_LE(f, vmax);
    ASSERT_GE(g, vmin);
    ASSERT_LE(g, vmax);
    bins[sparse::densityBin(g, vmin, vmax) * 256 + sparse::densityBin(f, vmin, vmax)]++;
  });
  EXPECT_EQ(bins, lh.histogram());
  EXPECT_EQ(histogramSum(lh), static_cast<std::uint64_t>(s.info.voxelCount()));
  EXPECT_LE(lh.limitedTraces(), 2 * lh.tracedVoxels());
}

void expectIdentical(const Scan& s, const sparse::LhVolume& a, const sparse::LhVolume& b) {
  EXPECT_EQ(a.histogram(), b.histogram());
  EXPECT_EQ(a.tracedVoxels(), b.tracedVoxels());
  EXPECT_EQ(a.limitedTraces(), b.limitedTraces());
  EXPECT_EQ(a.threshold(), b.threshold());
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    ASSERT_EQ(a.first(x, y, z), b.first(x, y, z)) << x << "," << y << "," << z;
    ASSERT_EQ(a.second(x, y, z), b.second(x, y, z)) << x << "," << y << "," << z;
  });
}

}  // namespace

TEST(Lh, SpherePhantomHomogeneousVoxelsTakeTheirOwnValueTwice) {
  const Scan s = spherePhantom();
  const sparse::Volume volume = s.volume();
  const sparse::LhVolume lh = sparse::computeLh(volume, {});
  ASSERT_GT(lh.threshold(), 0.0);
  ASSERT_GT(lh.tracedVoxels(), 0);
  std::int64_t homogeneous = 0;
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    if (s.gradient(x, y, z) >= lh.threshold()) return;
    ++homogeneous;
    ASSERT_EQ(lh.first(x, y, z), s.at(x, y, z));
    ASSERT_EQ(lh.second(x, y, z), s.at(x, y, z));
  });
  EXPECT_EQ(homogeneous + lh.tracedVoxels(), s.info.voxelCount());
  expectSane(s, volume, lh);
}

TEST(Lh, SpherePhantomBoundaryVoxelsAreMirroredOnBothSides) {
  const Scan s = spherePhantom();
  const sparse::Volume volume = s.volume();
  for (const double step : {0.25, 0.5, 1.0}) {
    sparse::LhOptions o;
    o.stepSize = step;
    o.maxSteps = static_cast<int>(std::ceil(12.0 / step));
    const sparse::LhVolume lh = sparse::computeLh(volume, o);
    const double tolerance = 0.03 * (kInside - kOutside);
    std::int64_t insideChecked = 0, outsideChecked = 0;
    forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      if (s.gradient(x, y, z) < lh.threshold()) return;
      const double d = sphereDistance(x, y, z);
      if (std::abs(d) < 0.5) return;  // the own side is ambiguous right at the boundary
      const bool inside = d < 0;
      const double own = inside ? kInside : kOutside, other = inside ? kOutside : kInside;
      ASSERT_NEAR(lh.first(x, y, z), own, tolerance) << "step " << step << " at " << x << "," << y << "," << z;
      ASSERT_NEAR(lh.second(x, y, z), other, tolerance) << "step " << step << " at " << x << "," << y << "," << z;
      (inside ? insideChecked : outsideChecked)++;
    });
    EXPECT_GT(insideChecked, 100);
    EXPECT_GT(outsideChecked, 100);
    expectSane(s, volume, lh);
  }
}

TEST(Lh, DerivedThresholdFollowsTheRule) {
  const Scan s = spherePhantom();
  const sparse::Volume volume = s.volume();
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  const sparse::Histograms h = sparse::computeHistograms(volume, stats.gradientMax);
  const double t = sparse::deriveHomogeneityThreshold(volume, h);
  EXPECT_GE(t, stats.gradientMax / 64.0);
  EXPECT_LT(t, stats.gradientMax / 4.0);
  EXPECT_EQ(sparse::computeLh(volume, {}, nullptr, &h).threshold(), t);
  EXPECT_EQ(sparse::computeLh(volume, {}).threshold(), t);
}

TEST(Lh, NoisyScanNeverHomogeneousStopsWithinTheStepLimit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(1000.0, 9000.0);
  const Scan s = makeScan({29, 33, 21}, [&](std::int64_t, std::int64_t, std::int64_t) { return noise(rng); });
  const sparse::Volume volume = s.volume();
  sparse::LhOptions o;
  o.homogeneityThreshold = 1e-3;
  o.maxSteps = 8;
  const sparse::LhVolume lh = sparse::computeLh(volume, o);
  EXPECT_GT(lh.tracedVoxels(), s.info.voxelCount() * 9 / 10);
  EXPECT_GT(lh.limitedTraces(), 0);
  expectSane(s, volume, lh);
}

TEST(Lh, LinearRampPlateauTracesEndAtTheLimitWithinReach) {
  // A ramp of 100 a voxel along x: the gradient never drops below the threshold inside.
  const Scan s = makeScan({64, 12, 10}, [](std::int64_t x, std::int64_t, std::int64_t) { return 1000.0 + 100.0 * x; });
  const sparse::Volume volume = s.volume();
  sparse::LhOptions o;
  o.homogeneityThreshold = 1.0;
  o.stepSize = 0.5;
  o.maxSteps = 8;
  const sparse::LhVolume lh = sparse::computeLh(volume, o);
  EXPECT_EQ(lh.tracedVoxels(), s.info.voxelCount());
  EXPECT_EQ(lh.limitedTraces(), 2 * lh.tracedVoxels());  // every trace ends at the limit or the edge
  const double reach = o.stepSize * o.maxSteps * 100.0 + 1e-6;
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    ASSERT_LE(std::abs(lh.first(x, y, z) - s.at(x, y, z)), reach);
    ASSERT_LE(std::abs(lh.second(x, y, z) - s.at(x, y, z)), reach);
  });
  expectSane(s, volume, lh);
}

TEST(Lh, ConstantScanIsAllHomogeneous) {
  const Scan s = makeScan({20, 17, 9}, [](std::int64_t, std::int64_t, std::int64_t) { return 500.0; });
  const sparse::Volume volume = s.volume();
  const sparse::LhVolume lh = sparse::computeLh(volume, {});
  EXPECT_EQ(lh.threshold(), 0.0);
  EXPECT_EQ(lh.tracedVoxels(), 0);
  EXPECT_EQ(lh.histogram()[0], static_cast<std::uint64_t>(s.info.voxelCount()));
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    ASSERT_EQ(lh.first(x, y, z), 500.0);
    ASSERT_EQ(lh.second(x, y, z), 500.0);
  });
  // An explicit threshold of 0: zero gradients are still homogeneous, never NaN.
  sparse::LhOptions o;
  o.homogeneityThreshold = 0.0;
  const sparse::LhVolume zero = sparse::computeLh(volume, o);
  EXPECT_EQ(zero.tracedVoxels(), 0);
  expectSane(s, volume, zero);
}

TEST(Lh, OneVoxelThickScan) {
  const Scan s = makeScan({40, 30, 1}, [](std::int64_t x, std::int64_t y, std::int64_t) {
    const double d = std::hypot(x - 19.5, y - 14.2) - 8.0;
    return kOutside + (kInside - kOutside) * 0.5 * std::erfc(d / (kSigma * std::sqrt(2.0)));
  });
  const sparse::Volume volume = s.volume();
  const sparse::LhVolume lh = sparse::computeLh(volume, {});
  ASSERT_GT(lh.tracedVoxels(), 0);
  expectSane(s, volume, lh);
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double d = std::hypot(x - 19.5, y - 14.2) - 8.0;
    if (s.gradient(x, y, z) < lh.threshold() || std::abs(d) < 0.5) return;
    ASSERT_NEAR(lh.first(x, y, z), d < 0 ? kInside : kOutside, 0.05 * (kInside - kOutside)) << x << "," << y;
    ASSERT_NEAR(lh.second(x, y, z), d < 0 ? kOutside : kInside, 0.05 * (kInside - kOutside)) << x << "," << y;
  });
}

TEST(Lh, IdenticalForAnyThreadCount) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 300.0);
  const Scan s = makeScan({70, 52, 45}, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double d = sphereDistance(x, y, z);
    const double v = kOutside + (kInside - kOutside) * 0.5 * std::erfc(d / (kSigma * std::sqrt(2.0)));
    return x > 50 ? std::clamp(v + noise(rng), 0.0, 65535.0) : v;
  });
  const sparse::Volume volume = s.volume();
  std::vector<sparse::LhVolume> runs;
  for (int threads : {1, 2, 16}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    runs.push_back(sparse::computeLh(volume, {}));
  }
  ASSERT_GT(runs[0].tracedVoxels(), 0);
  expectIdentical(s, runs[0], runs[1]);
  expectIdentical(s, runs[0], runs[2]);
}

namespace {

// One trace as sparse/lh.h defines it, taken alone, one sample after the other from the block
// table's TrilinearSampler (stored units, spacing 1).
double plainTrace(const sparse::TrilinearSampler<sparse::UInt16Tree>& sampler, const std::array<std::int64_t, 3>& dims,
                  std::array<double, 3> p, std::array<double, 3> g, double v, double sign, double threshold,
                  const sparse::LhOptions& o, bool* limited) {
  double bestMag2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2], best = v;
  *limited = true;
  for (int s = 0; s < o.maxSteps; ++s) {
    const double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(n > 0.0)) return best;
    for (int a = 0; a < 3; ++a) {
      p[a] += sign * o.stepSize / n * g[a];
      if (!(p[a] >= 0.0 && p[a] <= static_cast<double>(dims[a] - 1))) return best;
    }
    const sparse::TrilinearSample t = sampler.sample(p[0], p[1], p[2]);
    if (t.magnitude2 < threshold * threshold || t.magnitude2 == 0.0) {
      *limited = false;
      return t.value;
    }
    if (t.magnitude2 < bestMag2) {
      bestMag2 = t.magnitude2;
      best = t.value;
    }
    g = {t.gradient[0], t.gradient[1], t.gradient[2]};
  }
  return best;
}

}  // namespace

// The block tracer (traces side by side, in vector lanes or scalar ones, samples from a dense
// window, windows that keep their columns from one block to the next) gives every voxel exactly
// the pair that traces taken one by one from the block table give: interior and border blocks, a
// scan of partial blocks, a short step limit that many traces reach.
class LhLanes : public ::testing::TestWithParam<bool> {};

TEST_P(LhLanes, EveryVoxelEqualsItsTracesTakenOneByOne) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 900.0);
  const Scan s = makeScan({45, 38, 29}, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double v = kOutside + (kInside - kOutside) * 0.5 * std::erfc(sphereDistance(x, y, z) / (kSigma * std::sqrt(2.0)));
    return std::clamp(v + (y > 20 ? noise(rng) : 0.0), 0.0, 65535.0);
  });
  const sparse::Volume volume = s.volume();
  ASSERT_EQ(volume.info().scale, 1.0);
  ASSERT_EQ(volume.info().offset, 0.0);
  sparse::LhOptions o;
  o.stepSize = 0.7;
  o.maxSteps = 5;
  o.vectorLanes = GetParam();
  const sparse::LhVolume lh = sparse::computeLh(volume, o);
  const auto& grid = static_cast<const sparse::UInt16Grid&>(*volume.impl().grid);
  const sparse::BlockTable<sparse::UInt16Tree> table(grid.tree(), s.info.dims);
  const sparse::TrilinearSampler<sparse::UInt16Tree> sampler(table, sparse::GradientScale(s.info.spacing));
  std::int64_t traced = 0, limited = 0;
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const double v = s.at(x, y, z);
    const std::array<double, 3> g = {(s.at(x + 1, y, z) - s.at(x - 1, y, z)) * 0.5, (s.at(x, y + 1, z) - s.at(x, y - 1, z)) * 0.5,
                                     (s.at(x, y, z + 1) - s.at(x, y, z - 1)) * 0.5};
    double want[2] = {v, v};
    if (std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) >= lh.threshold()) {
      const std::array<double, 3> p = {double(x), double(y), double(z)};
      bool limHigh = false, limLow = false;
      const double high = plainTrace(sampler, s.info.dims, p, g, v, +1.0, lh.threshold(), o, &limHigh);
      const double low = plainTrace(sampler, s.info.dims, p, g, v, -1.0, lh.threshold(), o, &limLow);
      const bool lowSide = v < 0.5 * (low + high);
      want[0] = std::clamp(std::round(lowSide ? low : high), 0.0, 65535.0);
      want[1] = std::clamp(std::round(lowSide ? high : low), 0.0, 65535.0);
      ++traced;
      limited += int(limHigh) + int(limLow);
    }
    ASSERT_EQ(lh.first(x, y, z), want[0]) << x << "," << y << "," << z;
    ASSERT_EQ(lh.second(x, y, z), want[1]) << x << "," << y << "," << z;
  });
  EXPECT_EQ(lh.tracedVoxels(), traced);
  EXPECT_EQ(lh.limitedTraces(), limited);
  EXPECT_GT(traced, 3000);
  EXPECT_GT(limited, 500);
}

INSTANTIATE_TEST_SUITE_P(Lh, LhLanes, ::testing::Values(true, false),
                         [](const auto& param) { return param.param ? "VectorLanes" : "ScalarLanes"; });

// The vector lanes give the scalar lanes' bits: where the gradient's scale is a division (no
// exact reciprocal), on noise, with traces up to the step limit, and with long traces on a wide
// edge that leave the block's window (the scalar fallback). On x86-64
// they must be there: otherwise both runs would be the scalar lanes.
TEST(Lh, VectorLanesGiveTheScalarLanesBits) {
#if defined(__x86_64__)
  EXPECT_TRUE(sparse::lhVectorLanesAvailable());
#endif
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 2500.0);
  auto sphere = [&](double sigma, bool noisy) {
    return makeScan({61, 40, 35}, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const double v = kOutside + (kInside - kOutside) * 0.5 * std::erfc(sphereDistance(x, y, z) / (sigma * std::sqrt(2.0)));
      return std::clamp(v + (noisy && x > 30 ? noise(rng) : 0.0), 0.0, 65535.0);
    });
  };
  struct Case {
    Scan scan;
    double step;
    int maxSteps;
  };
  Case cases[] = {{sphere(kSigma, true), 0.5, 16}, {sphere(4.0, false), 1.7, 6}};
  cases[0].scan.info.spacing = {0.3, 0.3, 0.7};
  for (const Case& c : cases) {
    const sparse::Volume volume = c.scan.volume();
    sparse::LhOptions vector;
    vector.stepSize = c.step;
    vector.maxSteps = c.maxSteps;
    sparse::LhOptions scalar = vector;
    scalar.vectorLanes = false;
    const sparse::LhVolume a = sparse::computeLh(volume, vector);
    const sparse::LhVolume b = sparse::computeLh(volume, scalar);
    ASSERT_GT(a.tracedVoxels(), 5000);
    EXPECT_GT(a.limitedTraces(), 500);
    expectIdentical(c.scan, a, b);
  }
}

TEST(Lh, ErrorAgainstItselfIsZeroAndAgainstACoarseRunSmall) {
  const Scan s = spherePhantom();
  const sparse::Volume volume = s.volume();
  sparse::LhOptions fine;
  fine.stepSize = 0.1;
  fine.maxSteps = 200;
  const sparse::LhVolume ref = sparse::computeLh(volume, fine);
  const sparse::LhError self = sparse::lhError(ref, ref, volume);
  EXPECT_EQ(self.maxAbs, 0.0);
  EXPECT_EQ(self.meanAbs, 0.0);
  EXPECT_GT(self.voxels, 0);
  // The defaults are close to the reference; a short, coarse trace is further off.
  const sparse::LhError defaults = sparse::lhError(sparse::computeLh(volume, {}), ref, volume);
  EXPECT_LT(defaults.meanAbs, 0.03 * (kInside - kOutside));
  sparse::LhOptions coarse;
  coarse.stepSize = 1.0;
  coarse.maxSteps = 2;
  const sparse::LhError e = sparse::lhError(sparse::computeLh(volume, coarse), ref, volume);
  EXPECT_GT(e.meanAbs, defaults.meanAbs);
  EXPECT_GT(e.maxAbs, 0.0);
}

TEST(Lh, VdbExportHasTwoFloatGridsWithTheValues) {
  const Scan s = spherePhantom();
  const sparse::Volume volume = s.volume();
  const sparse::LhVolume lh = sparse::computeLh(volume, {});
  test::TempDir tmp;
  const std::string path = tmp.file("lh.vdb");
  sparse::writeLhVdb(lh, volume, path);
  openvdb::io::File file(path);
  file.open(false);
  auto grids = file.getGrids();
  file.close();
  openvdb::FloatGrid::Ptr first, second;
  for (const auto& g : *grids) {
    if (g->getName() == "lh_first") first = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
    if (g->getName() == "lh_second") second = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
  }
  ASSERT_TRUE(first);
  ASSERT_TRUE(second);
  EXPECT_EQ(first->metaValue<double>("ctvdb_lh_threshold"), lh.threshold());
  EXPECT_EQ(first->metaValue<std::string>("ctvdb_version"), std::string(CTVDB_VERSION));
  const auto fa = first->getConstAccessor();
  const auto sa = second->getConstAccessor();
  forEachVoxel(s.info, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const openvdb::Coord c{int(x), int(y), int(z)};
    ASSERT_EQ(fa.getValue(c), static_cast<float>(lh.first(x, y, z)));
    ASSERT_EQ(sa.getValue(c), static_cast<float>(lh.second(x, y, z)));
  });
}
