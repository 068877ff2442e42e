// Numerical hard cases outside the renderers: LH tracing on noise, plateaus and flat regions;
// constant, 1x1x1, non-power-of-two and very anisotropic scans through every analysis; exact SAT
// sums at the maximum LUT opacity; histogram bins past 2^32 written out; region growing over one
// region that crosses every leaf and thread border; a running mean over 1e8 voxels.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "gpu/block_culling.h"
#include "gpu/block_culling_2d.h"
#include "io/transfer_function_2d.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/histogram_csv.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/material_levels.h"
#include "sparse/pore_defaults.h"
#include "sparse/pores.h"
#include "sparse/running_mean.h"
#include "tests/stability/stability_support.h"

namespace ctvdb {
namespace {

// Every LH value lies in the scan's range: a trace only ever reports densities it sampled.
void expectLhInRange(const sparse::LhVolume& lh, const sparse::Volume& v) {
  const auto& d = v.scan().dims;
  const double lo = v.info().minValue, hi = v.info().maxValue;
  for (std::int64_t z = 0; z < d[2]; ++z)
    for (std::int64_t y = 0; y < d[1]; ++y)
      for (std::int64_t x = 0; x < d[0]; ++x) {
        const double a = lh.first(x, y, z), b = lh.second(x, y, z);
        ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << x << "," << y << "," << z;
        ASSERT_GE(std::min(a, b), lo - 1e-6);
        ASSERT_LE(std::max(a, b), hi + 1e-6);
      }
}

TEST(LhHardCases, NoiseTracesStopWithinTheStepLimit) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(0, 4000);
  const auto v = test::makeU16({21, 19, 17}, [&](auto, auto, auto) { return noise(rng); });
  sparse::LhOptions o;
  o.homogeneityThreshold = 1e-3;  // nothing is homogeneous: every voxel traces, both ways
  o.maxSteps = 12;
  const auto lh = sparse::computeLh(v, o);
  EXPECT_EQ(lh.tracedVoxels(), v.scan().voxelCount());
  EXPECT_LE(lh.limitedTraces(), 2 * lh.tracedVoxels());
  EXPECT_GT(lh.limitedTraces(), 0);
  expectLhInRange(lh, v);
  std::uint64_t total = 0;
  for (auto c : lh.histogram()) total += c;
  EXPECT_EQ(total, static_cast<std::uint64_t>(v.scan().voxelCount()));
}

TEST(LhHardCases, PlateauThatNeverBecomesHomogeneousHitsTheLimit) {
  // A steady ramp: the gradient is the same everywhere and above the threshold, so no trace ever
  // finds a homogeneous sample; each must end at the step limit or the edge.
  const auto v = test::makeU16({40, 9, 9}, [](auto x, auto, auto) { return 1000 + 50 * x; });
  sparse::LhOptions o;
  o.homogeneityThreshold = 10.0;  // the ramp's gradient is 50
  o.maxSteps = 8;
  o.stepSize = 0.5;
  const auto lh = sparse::computeLh(v, o);
  EXPECT_EQ(lh.tracedVoxels(), v.scan().voxelCount());
  EXPECT_EQ(lh.limitedTraces(), 2 * lh.tracedVoxels());
  expectLhInRange(lh, v);
  // Away from the edges: the lowest-gradient sample on a constant-gradient path is the start
  // (ties keep the first), so both values stay within 8 steps * 0.5 voxels * 50 of the voxel.
  for (std::int64_t x = 6; x < 34; ++x) {
    const double own = 1000 + 50 * x;
    EXPECT_LE(std::abs(lh.first(x, 4, 4) - own), 8 * 0.5 * 50 + 1e-9) << x;
    EXPECT_LE(std::abs(lh.second(x, 4, 4) - own), 8 * 0.5 * 50 + 1e-9) << x;
  }
}

TEST(LhHardCases, FlatRegionsAreHomogeneousNeverNaN) {
  // Zero gradient everywhere, threshold 0 (derived for a constant scan): a zero gradient is
  // homogeneous, never a division by zero.
  const auto v = test::makeU16({10, 10, 10}, [](auto, auto, auto) { return 1234; });
  const auto lh = sparse::computeLh(v, {});
  EXPECT_EQ(lh.threshold(), 0.0);
  EXPECT_EQ(lh.tracedVoxels(), 0);
  EXPECT_EQ(lh.first(3, 4, 5), 1234.0);
  EXPECT_EQ(lh.second(3, 4, 5), 1234.0);
}

// A constant scan and a 1x1x1 scan through every analysis: finite figures, no pores, no NaN.
void everyAnalysisIsFinite(const sparse::Volume& v) {
  const auto stats = sparse::computeLeafStats(v);
  EXPECT_EQ(stats.gradientMax, 0.0);
  const auto h = sparse::computeHistograms(v, stats.gradientMax);
  EXPECT_EQ(h.density[0], static_cast<std::uint64_t>(v.scan().voxelCount()));
  EXPECT_EQ(h.at(0, 0), static_cast<std::uint64_t>(v.scan().voxelCount()));
  const auto levels = sparse::findMaterialLevels(h);
  for (double p : levels.peaks) EXPECT_TRUE(std::isfinite(p));
  for (double t : levels.thresholds) EXPECT_TRUE(std::isfinite(t));
  EXPECT_TRUE(std::isfinite(levels.noiseSigma));
  const auto settings = sparse::derivePoreSettings(h, v.scan().voxelCount());
  ASSERT_FALSE(settings.features.thresholds.empty());
  for (double t : settings.features.thresholds) EXPECT_TRUE(std::isfinite(t));
  EXPECT_GE(settings.features.minSize, 1);
  const auto fs = sparse::computeFeatureSize(v, stats, settings.features);
  std::int64_t sum = 0;
  for (const auto& r : fs.regions()) sum += r.size;
  EXPECT_EQ(sum, v.scan().voxelCount());
  EXPECT_EQ(fs.regions().size(), 1u);  // one value: one region
  EXPECT_TRUE(sparse::findPores(v, fs, settings.pores).empty());
  const auto lh = sparse::computeLh(v, {}, nullptr, &h);
  EXPECT_EQ(lh.tracedVoxels(), 0);
  expectLhInRange(lh, v);
}

TEST(DegenerateScans, ConstantScanEveryAnalysis) {
  everyAnalysisIsFinite(test::makeU16({37, 21, 9}, [](auto, auto, auto) { return 31000; }));
  everyAnalysisIsFinite(test::makeFloat({16, 16, 16}, [](auto, auto, auto) { return -2.5f; }));
}

TEST(DegenerateScans, OneVoxelScanEveryAnalysis) {
  everyAnalysisIsFinite(test::makeU16({1, 1, 1}, [](auto, auto, auto) { return 9; }));
  everyAnalysisIsFinite(test::makeFloat({1, 1, 1}, [](auto, auto, auto) { return 0.0f; }));
}

TEST(DegenerateScans, NonPowerOfTwoAndAnisotropicSpacing) {
  // A ball (in world units) in a 13 x 7 x 5 scan with spacing 0.01 x 1 x 100: the gradient in
  // world units spans four orders of magnitude between the axes.
  const std::array<double, 3> sp{0.01, 1.0, 100.0};
  const auto v = test::makeU16({13, 7, 5}, [](auto x, auto y, auto z) { return 100 + 10 * x + 1000 * y + 20000 * (z > 2); },
                               sp);
  const auto stats = sparse::computeLeafStats(v);
  // x: 10 per voxel over 0.01 (500 per unit with central differences 20 / 0.02); y: 1000 per unit.
  EXPECT_NEAR(stats.gradientMax, std::sqrt(1000.0 * 1000.0 + 1000.0 * 1000.0 + 100.0 * 100.0), 1e-6);
  const auto h = sparse::computeHistograms(v, stats.gradientMax);
  std::uint64_t total = 0;
  for (auto c : h.densityGradient) total += c;
  EXPECT_EQ(total, 13u * 7u * 5u);
  sparse::LhOptions o;
  o.homogeneityThreshold = 1.0;
  const auto lh = sparse::computeLh(v, o);
  expectLhInRange(lh, v);
  sparse::FeatureSizeOptions fo;
  fo.thresholds = {10000};
  const auto fs = sparse::computeFeatureSize(v, stats, fo);
  EXPECT_EQ(fs.regions().size(), 2u);
}

TEST(SatHardCases, ExactIntegerSumsAtMaximumOpacity) {
  // Every LUT entry opaque: the 2D SAT's counts are exact integers for every rectangle.
  io::TransferFunction2D tf;
  tf.widgets.push_back(io::Widget::make(io::WidgetKind::Solid, 0, 0, 256, 256, {1, 1, 1, 1}));
  const auto lut = tf.lookupTable();
  for (const auto& e : lut) ASSERT_EQ(e[3], 1.0f);
  const gpu::OpacitySat2D sat(gpu::lutAlpha(lut));
  EXPECT_EQ(sat.count(0, 255, 0, 255), 65536u);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> bin(0, 255);
  for (int i = 0; i < 2000; ++i) {
    const int x0 = bin(rng), x1 = bin(rng), y0 = bin(rng), y1 = bin(rng);
    const std::uint32_t area = static_cast<std::uint32_t>((std::abs(x1 - x0) + 1) * (std::abs(y1 - y0) + 1));
    ASSERT_EQ(sat.count(x0, x1, y0, y1), area) << x0 << " " << x1 << " " << y0 << " " << y1;
  }
  // Clamped out-of-range queries count the table only.
  EXPECT_EQ(sat.count(-1000, 100000, -5, 300), 65536u);
  // A larger table (the SAT's uint32 must not overflow): 4096 x 4096 opaque entries.
  const gpu::OpacitySat2D big(std::vector<float>(4096u * 4096u, 1.0f), 4096, 4096);
  EXPECT_EQ(big.count(0, 4095, 0, 4095), 4096u * 4096u);
  EXPECT_EQ(big.count(1, 4094, 2, 4093), 4094u * 4092u);
  // The 1D table at full opacity: every range visible.
  const gpu::OpacitySat1D sat1(std::vector<float>(256, 1.0f));
  EXPECT_TRUE(sat1.anyVisible(0.0, 0.0));
  EXPECT_TRUE(sat1.anyVisible(1.0, 1.0));
  EXPECT_TRUE(sat1.anyVisible(0.3, 0.30001));
}

TEST(HistogramHardCases, BinsPast2To32WriteExactly) {
  std::vector<std::uint64_t> h(256 * 256, 0);
  h[0] = (std::uint64_t(1) << 32) + 17;
  h[256 * 256 - 1] = std::numeric_limits<std::uint64_t>::max();
  const std::string csv = sparse::histogram2dCsv(h);
  EXPECT_EQ(csv.rfind("4294967313,0,", 0), 0u);
  EXPECT_NE(csv.find(",18446744073709551615\n"), std::string::npos);
  EXPECT_EQ(sparse::densityBin(std::numeric_limits<double>::quiet_NaN(), 0, 1), 0);
  EXPECT_EQ(sparse::densityBin(1e300, 0, 1), 255);
  EXPECT_EQ(sparse::densityBin(-1e300, 0, 1), 0);
  EXPECT_EQ(sparse::densityBin(5, 5, 5), 0);
  EXPECT_EQ(sparse::gradientBin(std::numeric_limits<double>::infinity(), 1), 255);
  EXPECT_EQ(sparse::gradientBin(3, 0), 0);
}

// One air region spanning the whole scan, through every leaf and every thread's chunk: the scan
// is air except single material voxels on a 4-voxel lattice (each its own 1-voxel region), dims
// not multiples of 8. The air must come out as exactly one region, for 1, 2 and 16 threads alike.
TEST(RegionGrowingHardCases, OneRegionAcrossEveryLeafAndThreadBorder) {
  const std::array<std::int64_t, 3> dims{61, 43, 37};
  auto dot = [](std::int64_t x, std::int64_t y, std::int64_t z) { return x % 4 == 1 && y % 4 == 1 && z % 4 == 1; };
  const auto v = test::makeU16(dims, [&](auto x, auto y, auto z) { return dot(x, y, z) ? 5000 : 100; });
  std::int64_t dots = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) dots += dot(x, y, z);
  const auto stats = sparse::computeLeafStats(v);
  sparse::FeatureSizeOptions o;
  o.thresholds = {2500};
  std::vector<std::vector<float>> tags;
  for (int threads : {1, 2, 16}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const auto fs = sparse::computeFeatureSize(v, stats, o);
    int air = 0;
    std::int64_t material = 0;
    for (const auto& r : fs.regions()) {
      if (r.materialClass == 0) {
        ++air;
        EXPECT_EQ(r.size, v.scan().voxelCount() - dots);
        EXPECT_TRUE(r.touchesBorder);
      } else {
        EXPECT_EQ(r.size, 1);
        ++material;
      }
    }
    EXPECT_EQ(air, 1) << threads << " threads";
    EXPECT_EQ(material, dots) << threads << " threads";
    std::vector<float> t;
    for (std::int64_t z = 0; z < dims[2]; ++z)
      for (std::int64_t y = 0; y < dims[1]; ++y)
        for (std::int64_t x = 0; x < dims[0]; ++x) t.push_back(fs.featureSize(x, y, z));
    tags.push_back(std::move(t));
  }
  EXPECT_EQ(tags[0], tags[1]);
  EXPECT_EQ(tags[0], tags[2]);
}

// The running mean over 1e8 voxel values near 1e6 whose exact mean is known: within 1e-8.
TEST(RegionGrowingHardCases, RunningMeanOver1e8VoxelsIsStable) {
  constexpr std::int64_t n = 100'000'000;
  sparse::RunningMean mean;
  // Ten values 1e6 + 0.1 k - 0.45 repeat; as doubles their mean is 1e6 + (sum of the ten
  // doubles' offsets) / 10, computed exactly below in long double from the same doubles.
  double values[10];
  long double exact = 0;
  for (int k = 0; k < 10; ++k) {
    values[k] = 1e6 + 0.1 * k - 0.45;
    exact += static_cast<long double>(values[k]);
  }
  exact /= 10;
  for (std::int64_t i = 0; i < n; ++i) mean.add(values[i % 10]);
  EXPECT_EQ(mean.count(), n);
  EXPECT_NEAR(mean.mean(), static_cast<double>(exact), 1e-8);
  // Values far apart in magnitude: 1e8 ones after one 1e16 (a plain double sum never moves off
  // 1e16: each 1 is below half its ulp). The compensated sum keeps every one.
  sparse::RunningMean wide;
  wide.add(1e16);
  for (std::int64_t i = 0; i < n; ++i) wide.add(1.0);
  EXPECT_EQ(wide.sum(), 1e16 + 1e8);
  EXPECT_TRUE(std::isnan(sparse::RunningMean().mean()));
}

// Pores measured on a float scan whose values sit on a large offset (1e6): the mean density
// comes out to the offset's precision, not the sum's.
TEST(RegionGrowingHardCases, PoreMeanDensityOnLargeOffset) {
  const auto v = test::makeFloat({24, 24, 24}, [](auto x, auto y, auto z) {
    const bool pore = x >= 9 && x < 15 && y >= 9 && y < 15 && z >= 9 && z < 15;
    const bool part = x >= 2 && x < 22 && y >= 2 && y < 22 && z >= 2 && z < 22;
    return pore ? 1.0e6f + 0.25f : part ? 1.0e6f + 1000.0f : 1.0e6f;
  });
  const auto stats = sparse::computeLeafStats(v);
  sparse::FeatureSizeOptions o;
  o.thresholds = {1.0e6 + 500.0};
  const auto fs = sparse::computeFeatureSize(v, stats, o);
  sparse::PoreOptions po;
  po.airLevel = 1.0e6;
  po.materialLevel = 1.0e6 + 1000.0;
  const auto pores = sparse::findPores(v, fs, po);
  ASSERT_EQ(pores.size(), 1u);
  EXPECT_EQ(pores[0].voxels, 216);
  EXPECT_DOUBLE_EQ(pores[0].meanDensity, 1.0e6 + 0.25);
  EXPECT_DOUBLE_EQ(pores[0].centroidIndex[0], 11.5);
  EXPECT_TRUE(std::isfinite(pores[0].volume));
}

}  // namespace
}  // namespace ctvdb
