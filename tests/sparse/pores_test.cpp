// Pores (sparse/pores.h): accuracy on phantoms with known pores, the measurements of one
// analytic sphere, the border and surface rules, ids, thread independence and spacing.
#include "sparse/pores.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include "io/memory_source.h"
#include "io/phantom.h"
#include "sparse/feature_size.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/pore_defaults.h"
#include "sparse/pore_export.h"
#include "sparse/pore_validation.h"
#include "sparse/scan_cache.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

using Dims = std::array<std::int64_t, 3>;
using Vec = std::array<double, 3>;

constexpr double kAir = 2000, kGas = 3000, kMaterial = 22000, kThreshold = 12000;
constexpr double kBlur = 0.8;

double edge(double distanceInside) {  // blurred step: 1 deep inside, 0.5 on the surface
  return 0.5 * std::erfc(-distanceInside / (kBlur * std::sqrt(2.0)));
}

// Material fraction of the box [lo, hi] (continuous coordinates, voxel centres at integers).
double boxFraction(const Vec& p, const Vec& lo, const Vec& hi, bool blur) {
  double f = 1;
  for (int a = 0; a < 3; ++a) {
    if (blur) f *= edge(p[a] - lo[a]) + edge(hi[a] - p[a]) - 1.0;
    else f *= (p[a] > lo[a] && p[a] < hi[a]) ? 1.0 : 0.0;
  }
  return std::max(0.0, f);
}

struct Sphere {
  Vec c;
  double r;
};

// The ball of radius r convolved with the Gaussian point spread, at distance d from its centre:
// this keeps the ball's volume (a plain erfc of r - d would add 4 pi r sigma^2).
double blurredBall(double r, double d) {
  const double s = kBlur, k = 1.0 / (s * std::sqrt(2.0));
  if (d < 1e-9) return std::erf(r * k) - std::sqrt(2.0 / M_PI) * (r / s) * std::exp(-r * r / (2 * s * s));
  return 0.5 * (std::erf((r - d) * k) + std::erf((r + d) * k)) -
         s / (d * std::sqrt(2.0 * M_PI)) * (std::exp(-(r - d) * (r - d) / (2 * s * s)) - std::exp(-(r + d) * (r + d) / (2 * s * s)));
}

// A block of material in air with gas-filled spheres; blurred or sharp, noise free.
std::vector<std::uint16_t> render(const Dims& n, const Vec& lo, const Vec& hi, const std::vector<Sphere>& spheres,
                                  bool blur) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) {
        const Vec p = {double(x), double(y), double(z)};
        double value = kAir + (kMaterial - kAir) * boxFraction(p, lo, hi, blur);
        for (const auto& s : spheres) {
          const double d = std::sqrt((p[0] - s.c[0]) * (p[0] - s.c[0]) + (p[1] - s.c[1]) * (p[1] - s.c[1]) +
                                     (p[2] - s.c[2]) * (p[2] - s.c[2]));
          const double f = blur ? blurredBall(s.r, d) : (d <= s.r ? 1.0 : 0.0);
          value = value * (1 - f) + kGas * f;
        }
        v[i++] = static_cast<std::uint16_t>(std::lround(value));
      }
  return v;
}

struct Result {
  sparse::FeatureSize fs;
  std::vector<sparse::Pore> pores;
};

Result findPores(const Dims& n, const std::vector<std::uint16_t>& voxels, bool c26 = false, Vec spacing = {1, 1, 1},
                 Vec origin = {0, 0, 0}) {
  io::ScanInfo info;
  info.dims = n;
  info.type = io::VoxelType::UInt16;
  info.spacing = spacing;
  info.origin = origin;
  io::MemorySource<std::uint16_t> source(info, voxels);
  const sparse::Volume volume = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  sparse::FeatureSizeOptions fo;
  fo.thresholds = {kThreshold};
  fo.minSize = 3;
  fo.maxSize = 10240;
  fo.connectivity26 = c26;
  sparse::PoreOptions po;
  po.airLevel = kGas;
  po.materialLevel = kMaterial;
  Result r{sparse::computeFeatureSize(volume, stats, fo), {}};
  r.pores = sparse::findPores(volume, r.fs, po);
  return r;
}

void expectSamePores(const std::vector<sparse::Pore>& a, const std::vector<sparse::Pore>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].region, b[i].region);
    EXPECT_EQ(a[i].voxels, b[i].voxels);
    EXPECT_EQ(a[i].volumeVoxels, b[i].volumeVoxels);
    EXPECT_EQ(a[i].volume, b[i].volume);
    EXPECT_EQ(a[i].equivalentDiameter, b[i].equivalentDiameter);
    EXPECT_EQ(a[i].centroidIndex, b[i].centroidIndex);
    EXPECT_EQ(a[i].centroidWorld, b[i].centroidWorld);
    EXPECT_EQ(a[i].bboxMin, b[i].bboxMin);
    EXPECT_EQ(a[i].bboxMax, b[i].bboxMax);
    EXPECT_EQ(a[i].surfaceArea, b[i].surfaceArea);
    EXPECT_EQ(a[i].sphericity, b[i].sphericity);
    EXPECT_EQ(a[i].meanDensity, b[i].meanDensity);
    EXPECT_EQ(a[i].distanceToSurface, b[i].distanceToSurface);
  }
}

}  // namespace

// The validation flow of bench/pore_accuracy_bench.cpp on three 128^3 phantoms, derived defaults.
TEST(PoreAccuracy, PhantomsRecallPrecisionAndVolume) {
  std::vector<sparse::TruthPore> truth;
  std::vector<sparse::Pore> found;
  for (int seed = 1; seed <= 3; ++seed) {
    io::PhantomOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    io::PhantomSource source(o);
    const sparse::Volume v = sparse::ingest(source);
    const sparse::ScanAnalysis an = sparse::analyzeScan(v, sparse::ScanCache(false));
    const sparse::PoreSettings s = sparse::derivePoreSettings(an.histograms, v.scan().voxelCount());
    ASSERT_GE(s.features.minSize, 1);
    ASSERT_FALSE(s.features.thresholds.empty());
    const sparse::FeatureSize fs = sparse::computeFeatureSize(v, an.stats, s.features);
    const std::vector<sparse::Pore> pores = sparse::findPores(v, fs, s.pores);
    // Keep the phantoms apart in index space so pores of different seeds never match.
    const double shift = (seed - 1) * 1e6;
    const nlohmann::json t = io::phantomTruth(source);
    for (const auto& g : t["groups"]) {
      sparse::TruthPore tp;
      tp.group = g["group"].get<int>() + seed * 100000;
      tp.volumeVoxels = g["volume_voxels"].get<double>();
      double w = 0;
      for (const auto& p : t["pores"])
        if (p["group"] == g["group"]) {
          const double vol = p["volume_voxels"].get<double>();
          for (int k = 0; k < 3; ++k) tp.center[k] += vol * p["center_index"][k].get<double>();
          w += vol;
        }
      ASSERT_GT(w, 0);
      for (int k = 0; k < 3; ++k) tp.center[k] = tp.center[k] / w + (k == 0 ? shift : 0.0);
      truth.push_back(tp);
    }
    for (auto p : pores) {
      p.centroidIndex[0] += shift;
      found.push_back(p);
    }
  }
  const sparse::PoreValidation val = sparse::validatePores(truth, found);
  std::cout << "Pores in 3 phantoms of 128^3, derived defaults:\n" << val.table() << std::flush;
  const auto& big = val.atLeast1_5;
  EXPECT_GT(big.truth, 30);
  EXPECT_GE(big.recall(), 0.9);
  EXPECT_GE(big.precision(), 0.9);
  EXPECT_LT(big.meanAbsVolumeError, 0.15);
}

// One sphere pore of radius 4 in a block of material, blurred, noise free.
TEST(Pores, SpherePoreMeasurements) {
  const Dims n = {48, 44, 40};
  const Vec lo = {7.5, 7.5, 7.5}, hi = {40.5, 36.5, 32.5};
  const Sphere s{{18.3, 21.6, 20.2}, 4.0};
  const Result r = findPores(n, render(n, lo, hi, {s}, true));
  ASSERT_EQ(r.pores.size(), 1u);
  const sparse::Pore& p = r.pores[0];
  const double r3 = s.r * s.r * s.r;
  std::cout << "sphere r=4: voxels " << p.voxels << ", volume " << p.volumeVoxels << " (exact "
            << 4.0 / 3.0 * M_PI * r3 << "), area " << p.surfaceArea << " (exact " << 4 * M_PI * s.r * s.r
            << "), sphericity " << p.sphericity << ", mean density " << p.meanDensity << ", distance "
            << p.distanceToSurface << "\n";
  EXPECT_EQ(p.id, 1);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(p.centroidIndex[a], s.c[a], 0.1) << a;
    EXPECT_NEAR(p.centroidWorld[a], s.c[a], 0.1) << a;
    EXPECT_LE(p.bboxMin[a], std::ceil(s.c[a] - s.r + 0.5));
    EXPECT_GE(p.bboxMax[a], std::floor(s.c[a] + s.r - 0.5));
  }
  EXPECT_NEAR(p.volumeVoxels, 4.0 / 3.0 * M_PI * r3, 0.05 * 4.0 / 3.0 * M_PI * r3);
  EXPECT_DOUBLE_EQ(p.volume, p.volumeVoxels);
  EXPECT_NEAR(p.equivalentDiameter, 2 * s.r, 0.05 * 2 * s.r);
  EXPECT_GT(p.sphericity, 0.8);
  EXPECT_LT(p.sphericity, 1.2);
  EXPECT_NEAR(p.surfaceArea, 4 * M_PI * s.r * s.r, 0.2 * 4 * M_PI * s.r * s.r);
  // The pore's voxels are below the ISO-50 threshold; most of them sit at the gas level.
  EXPECT_GT(p.meanDensity, kGas - 1);
  EXPECT_LT(p.meanDensity, kGas + 0.25 * (kMaterial - kGas));
  const double faceDistance = s.c[0] - lo[0];  // the nearest face is x = 7.5
  EXPECT_NEAR(p.distanceToSurface, faceDistance - s.r, 1.5);
}

// A pore with a single voxel of material between it and the outside air stays a pore.
TEST(Pores, PoreOneVoxelUnderTheSurfaceStaysAPore) {
  const Dims n = {48, 40, 40};
  const Vec lo = {7.5, 3.5, 3.5}, hi = {44.5, 36.5, 36.5};  // material x = 8..44
  const Sphere s{{12.0, 20.0, 20.0}, 3.0};                 // pore x = 9..15: wall x = 8, air x = 7
  const auto voxels = render(n, lo, hi, {s}, false);
  ASSERT_EQ(voxels[(20 * n[1] + 20) * n[0] + 8], kMaterial);
  ASSERT_EQ(voxels[(20 * n[1] + 20) * n[0] + 9], kGas);
  ASSERT_EQ(voxels[(20 * n[1] + 20) * n[0] + 7], kAir);
  for (bool c26 : {false, true}) {
    const Result r = findPores(n, voxels, c26);
    ASSERT_EQ(r.pores.size(), 1u) << (c26 ? "26" : "6");
    const auto& p = r.pores[0];
    EXPECT_EQ(p.bboxMin[0], 9);
    EXPECT_EQ(p.bboxMax[0], 15);
    EXPECT_NEAR(p.centroidIndex[0], 12.0, 1e-9);
    EXPECT_NE(r.fs.regionOf(9, 20, 20), r.fs.regionOf(7, 20, 20));
    EXPECT_TRUE(r.fs.regions()[r.fs.regionOf(7, 20, 20)].touchesBorder);
    EXPECT_FALSE(r.fs.regions()[p.region].touchesBorder);
    // Centroid 12 to the air at x = 7, less the equivalent radius (about 3).
    EXPECT_GE(p.distanceToSurface, 0.0);
    EXPECT_NEAR(p.distanceToSurface, 5.0 - 0.5 * p.equivalentDiameter, 1e-9);
  }
}

// A pore cut by the scan's border is outside air, not a pore; the one inside still is.
TEST(Pores, PoreCutByTheScanBorderIsNotAPore) {
  const Dims n = {40, 32, 32};
  const Vec lo = {-10, -10, -10}, hi = {50, 50, 50};  // material fills the scan
  const Sphere cut{{1.0, 16.0, 16.0}, 3.0}, inside{{25.0, 16.0, 16.0}, 3.0};
  const Result r = findPores(n, render(n, lo, hi, {cut, inside}, false));
  ASSERT_EQ(r.pores.size(), 1u);
  EXPECT_NEAR(r.pores[0].centroidIndex[0], 25.0, 1e-9);
  EXPECT_TRUE(r.fs.regions()[r.fs.regionOf(0, 16, 16)].touchesBorder);
  EXPECT_EQ(r.fs.regions()[r.fs.regionOf(0, 16, 16)].materialClass, 0);
  // The cut pore is the outside air: the inside pore's distance is measured to it.
  EXPECT_NEAR(r.pores[0].distanceToSurface, (25.0 - 4.0) - 0.5 * r.pores[0].equivalentDiameter, 1e-9);
}

// Ids 1, 2 in block order (Z blocks outermost), and the same pores for 1 and 2 threads.
TEST(Pores, TwoPoresIdsInBlockOrderAndThreadIndependent) {
  const Dims n = {48, 40, 40};
  const Vec lo = {3.5, 3.5, 3.5}, hi = {43.5, 35.5, 35.5};
  const Sphere a{{35.2, 10.4, 10.1}, 3.0}, b{{10.3, 28.8, 28.6}, 2.5};  // a: block z 1; b: block z 3
  const auto voxels = render(n, lo, hi, {b, a}, true);
  std::vector<sparse::Pore> first;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Result r = findPores(n, voxels);
    ASSERT_EQ(r.pores.size(), 2u);
    EXPECT_EQ(r.pores[0].id, 1);
    EXPECT_EQ(r.pores[1].id, 2);
    EXPECT_NEAR(r.pores[0].centroidIndex[0], a.c[0], 0.2);
    EXPECT_NEAR(r.pores[0].centroidIndex[2], a.c[2], 0.2);
    EXPECT_NEAR(r.pores[1].centroidIndex[0], b.c[0], 0.2);
    EXPECT_NEAR(r.pores[1].centroidIndex[2], b.c[2], 0.2);
    EXPECT_GT(r.pores[0].volumeVoxels, r.pores[1].volumeVoxels);
    if (first.empty()) first = r.pores;
    else expectSamePores(r.pores, first);
  }
}

// Spacing scales volume and world centroid; index-space figures stay the same.
TEST(Pores, AnisotropicSpacingScalesVolumeAndCentroid) {
  const Dims n = {40, 36, 32};
  const Vec lo = {3.5, 3.5, 3.5}, hi = {35.5, 31.5, 27.5};
  const auto voxels = render(n, lo, hi, {{{20.3, 17.6, 15.2}, 3.5}}, true);
  const Result iso = findPores(n, voxels);
  const Vec spacing = {0.5, 0.8, 1.7}, origin = {10.0, -5.0, 3.25};
  const Result aniso = findPores(n, voxels, false, spacing, origin);
  ASSERT_EQ(iso.pores.size(), 1u);
  ASSERT_EQ(aniso.pores.size(), 1u);
  const auto &p = iso.pores[0], &q = aniso.pores[0];
  const double cell = spacing[0] * spacing[1] * spacing[2];
  EXPECT_EQ(q.voxels, p.voxels);
  EXPECT_NEAR(q.volumeVoxels, p.volumeVoxels, 1e-9 * p.volumeVoxels);
  EXPECT_NEAR(q.volume, p.volume * cell, 1e-9 * p.volume);
  EXPECT_NEAR(q.equivalentDiameter, std::cbrt(6 * q.volume / M_PI), 1e-9);
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(q.centroidIndex[a], p.centroidIndex[a]);
    EXPECT_NEAR(q.centroidWorld[a], origin[a] + p.centroidIndex[a] * spacing[a], 1e-9);
  }
  EXPECT_NE(q.surfaceArea, p.surfaceArea);
}

// --threshold moves the surface each pore is measured at (the local ISO fraction), not the
// candidates: the derived candidate threshold, and so the candidates and the null, stay.
TEST(PoreDefaults, GivenThresholdSetsTheLocalIsoFractionNotTheCandidates) {
  io::PhantomOptions o;
  o.dims = {64, 64, 64};
  io::PhantomSource source(o);
  const sparse::Volume v = sparse::ingest(source);
  const sparse::ScanAnalysis an = sparse::analyzeScan(v, sparse::ScanCache(false));
  const sparse::PoreSettings derived = sparse::derivePoreSettings(an.histograms, v.scan().voxelCount());
  ASSERT_FALSE(derived.features.thresholds.empty());
  const double A = derived.levels.peaks[0], M = derived.levels.peaks[derived.levels.mainMaterial];
  ASSERT_GT(M, A);
  sparse::PoreSettings moved = derived;
  sparse::setPoreThreshold(moved, A + 0.6 * (M - A));
  EXPECT_EQ(moved.features.thresholds, derived.features.thresholds);
  EXPECT_NEAR(moved.pores.isoFraction, 0.6, 1e-12);
  EXPECT_NEAR(derived.pores.isoFraction, 0.5, 1e-12);
  sparse::setPoreThreshold(moved, A - (M - A));  // below the air: clamped, never a negative fraction
  EXPECT_NEAR(moved.pores.isoFraction, 0.02, 1e-12);
}

// Very noisy scans: the material level, the thresholds beside it and the candidates' minimum come
// from the noise model's blocks where it chose them by their means and the histogram's peak lies
// off their level (60 views of the CT phantom: 23405 against 20312); otherwise nothing moves.
TEST(PoreDefaults, AVeryNoisyScanIsReLevelledFromTheNoiseModelsBlocks) {
  sparse::PoreSettings s;
  s.levels.peaks = {7000, 23400, 55000};
  s.levels.thresholds = {15200, 39200};
  s.levels.noiseSigma = 4500;
  s.features.thresholds = s.levels.thresholds;
  s.features.minSize = 3;
  s.features.maxSize = 10240;
  s.pores.materialLevel = 23400;
  sparse::NoiseModel noise;
  noise.blocksByMean = true;
  noise.measuredBlocks = 300;
  noise.level = 20000;
  noise.sigma = 7900;
  const std::int64_t voxels = 128 * 128 * 128;

  sparse::PoreSettings given = s;
  sparse::setPoreThreshold(given, 15200);  // a given threshold is against the histogram's levels
  sparse::relevelFromNoise(given, noise, voxels);
  EXPECT_EQ(given.levels.peaks[1], 23400);
  EXPECT_TRUE(given.relevelled.empty());

  sparse::NoiseModel quiet = noise;
  quiet.blocksByMean = false;  // blocks chosen by their voxels: the histogram's levels hold
  sparse::PoreSettings kept = s;
  sparse::relevelFromNoise(kept, quiet, voxels);
  EXPECT_EQ(kept.features.thresholds, s.features.thresholds);
  EXPECT_EQ(kept.features.minSize, 3);

  sparse::relevelFromNoise(s, noise, voxels);
  EXPECT_EQ(s.levels.peaks[1], 20000);
  EXPECT_EQ(s.pores.materialLevel, 20000);
  EXPECT_DOUBLE_EQ(s.levels.thresholds[0], 13500);
  EXPECT_DOUBLE_EQ(s.features.thresholds[0], 13500);
  EXPECT_DOUBLE_EQ(s.features.thresholds[1], 37500);  // midway to the denser material
  // p = Q(6500 / 7900) = 0.205: the smallest k with N p^k 6^(k-1) < 10^4 is 64 (6p > 1: the cap).
  EXPECT_EQ(s.features.minSize, 64);
  EXPECT_NE(s.relevelled.find("material 20000, pore threshold 13500"), std::string::npos) << s.relevelled;
}

// The .vdb for other tools: feature_size holds every voxel's tag, with a leaf only for the blocks
// whose voxels differ (the part's surface, too-big air against too-big material, is tiles), and
// pore_id each pore's id at exactly its voxels.
TEST(PoreExport, GridsHoldEveryTagAndIdWithLeavesOnlyWhereTagsDiffer) {
  const Dims n = {48, 40, 40};
  const auto voxels = render(n, {3.5, 3.5, 3.5}, {43.5, 35.5, 35.5}, {{{35.2, 10.4, 10.1}, 3.0}, {{10.3, 28.8, 28.6}, 2.5}}, true);
  io::ScanInfo info;
  info.dims = n;
  info.type = io::VoxelType::UInt16;
  io::MemorySource<std::uint16_t> source(info, voxels);
  const sparse::Volume volume = sparse::ingest(source);
  const Result r = findPores(n, voxels);
  ASSERT_EQ(r.pores.size(), 2u);
  test::TempDir tmp;
  sparse::writePoresVdb(volume, r.fs, r.pores, sparse::PoreSettings{}, tmp.file("p.vdb"));

  openvdb::io::File file(tmp.file("p.vdb"));
  file.open();
  const auto tags = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("feature_size"));
  const auto ids = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("pore_id"));
  ASSERT_TRUE(tags && ids);
  auto tagAt = tags->getConstAccessor();
  std::int64_t mixedBlocks = 0, surfaceBlocks = 0;
  for (std::int64_t bz = 0; bz < 5; ++bz)
    for (std::int64_t by = 0; by < 5; ++by)
      for (std::int64_t bx = 0; bx < 6; ++bx) {
        bool differ = false;
        const float first = r.fs.featureSize(bx * 8, by * 8, bz * 8);
        for (std::int64_t z = bz * 8; z < bz * 8 + 8; ++z)
          for (std::int64_t y = by * 8; y < by * 8 + 8; ++y)
            for (std::int64_t x = bx * 8; x < bx * 8 + 8; ++x) {
              const float t = r.fs.featureSize(x, y, z);
              ASSERT_EQ(tagAt.getValue(openvdb::Coord(int(x), int(y), int(z))), t) << x << " " << y << " " << z;
              differ = differ || t != first;
            }
        const std::int64_t b = (bz * 5 + by) * 6 + bx;
        mixedBlocks += differ;
        surfaceBlocks += !differ && !r.fs.blockIsUniform(b);
      }
  EXPECT_EQ(static_cast<std::int64_t>(tags->tree().leafCount()), mixedBlocks);
  EXPECT_GT(surfaceBlocks, 0);  // blocks of two regions that are tiles
  std::int64_t poreVoxels = 0;
  auto idAt = ids->getConstAccessor();
  for (const auto& p : r.pores) {
    poreVoxels += p.voxels;
    for (const auto& v : p.voxelList) EXPECT_EQ(idAt.getValue(openvdb::Coord(v[0], v[1], v[2])), float(p.id));
  }
  EXPECT_EQ(static_cast<std::int64_t>(ids->activeVoxelCount()), poreVoxels);

  // Given the pores to keep no voxel lists (the CLI's last use of them), the file is the same
  // and only the voxel lists are gone.
  std::vector<sparse::Pore> released = r.pores;
  sparse::writePoresVdb(volume, r.fs, std::move(released), sparse::PoreSettings{}, tmp.file("released.vdb"));
  EXPECT_EQ(test::readBytes(tmp.file("released.vdb")), test::readBytes(tmp.file("p.vdb")));
  ASSERT_EQ(released.size(), r.pores.size());
  for (std::size_t i = 0; i < released.size(); ++i) {
    EXPECT_TRUE(released[i].voxelList.empty());
    EXPECT_EQ(released[i].id, r.pores[i].id);
    EXPECT_EQ(released[i].voxels, r.pores[i].voxels);
  }
}
