// The whole pore search (sparse/pore_search.h) on synthetic scans with known answers: a noise dip
// in the blurred edge is no pore while a real pore at the same depth is; pores at the centre and
// at the rim of a 20 % cupped part are found alike; a pore that blur joins to the outside air is
// found and marked open to the surface; on a scan of pure correlated noise the empirical null
// predicts the false pores counted within a factor 2; chunked and threaded runs agree.
#include "sparse/pore_search.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/ingest.h"
#include "sparse/pore_defaults.h"
#include "sparse/scan_cache.h"

using namespace ctvdb;

namespace {

using Dims = std::array<std::int64_t, 3>;
using Vec = std::array<double, 3>;

constexpr double kAir = 2000, kMaterial = 22000;
constexpr double kEdge = 1.0;  // the blur's sigma, voxels

double edge(double inside) { return 0.5 * std::erfc(-inside / (kEdge * std::sqrt(2.0))); }

// The ball of radius r convolved with the Gaussian point spread, at distance d from its centre.
double blurredBall(double r, double d) {
  const double s = kEdge, k = 1.0 / (s * std::sqrt(2.0));
  if (d < 1e-9) return std::erf(r * k) - std::sqrt(2.0 / M_PI) * (r / s) * std::exp(-r * r / (2 * s * s));
  return 0.5 * (std::erf((r - d) * k) + std::erf((r + d) * k)) -
         s / (d * std::sqrt(2.0 * M_PI)) * (std::exp(-(r - d) * (r - d) / (2 * s * s)) - std::exp(-(r + d) * (r + d) / (2 * s * s)));
}

struct Sphere {
  Vec c;
  double r;
};

struct Scene {
  Dims n{64, 64, 64};
  Vec lo{6.5, 6.5, 6.5}, hi{57.5, 57.5, 57.5};  // the block of material
  std::vector<Sphere> pores;
  double noise = 0;           // sigma of the noise, grey values
  int noiseTaps = 1;          // box filter of the noise along x and y (correlated noise)
  double cupping = 0;         // relative drop of the material level at the block's centre
  std::uint32_t seed = 1;
  std::function<void(std::vector<double>&)> edit;  // changes to the noise-free values
};

sparse::Volume render(const Scene& s) {
  const auto& n = s.n;
  std::vector<double> v(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  const Vec mid = {0.5 * (s.lo[0] + s.hi[0]), 0.5 * (s.lo[1] + s.hi[1]), 0.5 * (s.lo[2] + s.hi[2])};
  const double half = 0.5 * (s.hi[0] - s.lo[0]);
  std::size_t i = 0;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x, ++i) {
        const Vec p = {double(x), double(y), double(z)};
        double f = 1, r2 = 0;
        for (int a = 0; a < 3; ++a) {
          f *= edge(p[a] - s.lo[a]) + edge(s.hi[a] - p[a]) - 1.0;
          r2 += (p[a] - mid[a]) * (p[a] - mid[a]);
        }
        const double material = kMaterial - s.cupping * (kMaterial - kAir) * std::max(0.0, 1.0 - r2 / (3 * half * half));
        double value = kAir + (material - kAir) * std::max(0.0, f);
        for (const auto& q : s.pores) {
          const double d = std::sqrt((p[0] - q.c[0]) * (p[0] - q.c[0]) + (p[1] - q.c[1]) * (p[1] - q.c[1]) +
                                     (p[2] - q.c[2]) * (p[2] - q.c[2]));
          const double g = blurredBall(q.r, d);
          value = value * (1 - g) + kAir * g;
        }
        v[i] = value;
      }
  if (s.edit) s.edit(v);
  if (s.noise > 0) {
    std::mt19937 rng(s.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const int t = s.noiseTaps;
    const std::int64_t wx = n[0] + t, wy = n[1] + t;
    std::vector<double> white(static_cast<std::size_t>(wx * wy * n[2]));
    for (double& w : white) w = normal(rng);
    i = 0;
    for (std::int64_t z = 0; z < n[2]; ++z)
      for (std::int64_t y = 0; y < n[1]; ++y)
        for (std::int64_t x = 0; x < n[0]; ++x, ++i) {
          double sum = 0;
          for (int dy = 0; dy < t; ++dy)
            for (int dx = 0; dx < t; ++dx) sum += white[static_cast<std::size_t>((z * wy + y + dy) * wx + x + dx)];
          v[i] += s.noise * sum / t;
        }
  }
  std::vector<std::uint16_t> stored(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) stored[k] = static_cast<std::uint16_t>(std::clamp(std::lround(v[k]), 0L, 65535L));
  io::ScanInfo info;
  info.dims = n;
  info.type = io::VoxelType::UInt16;
  io::MemorySource<std::uint16_t> source(info, std::move(stored));
  return sparse::ingest(source);
}

struct Found {
  sparse::PoreSearch search;
  sparse::ScanAnalysis analysis;
};

Found search(const sparse::Volume& v, std::optional<double> minSignificance = std::nullopt) {
  Found f;
  f.analysis = sparse::analyzeScan(v, sparse::ScanCache(false));
  sparse::PoreSettings s = sparse::derivePoreSettings(f.analysis.histograms, v.scan().voxelCount());
  s.minSignificance = minSignificance;
  f.search = sparse::searchPores(v, f.analysis.stats, s);
  return f;
}

const sparse::Pore* poreNear(const std::vector<sparse::Pore>& pores, const Vec& c, double within) {
  for (const auto& p : pores)
    if (std::hypot(p.centroidIndex[0] - c[0], p.centroidIndex[1] - c[1], p.centroidIndex[2] - c[2]) <= within) return &p;
  return nullptr;
}

}  // namespace

// A dip of two voxels in the blurred edge, pushed just below the pore threshold (as noise does),
// is no pore; a real pore of radius 2 at the same depth under the surface is.
TEST(PoreSearch, SurfaceNoiseDipIsNoPoreButAPoreAtItsDepthIs) {
  Scene s;
  s.noise = 600;
  s.pores = std::vector<Sphere>{{{32, 32, 6.5 + 0.6 + 2.0}, 2.0}};  // 0.6 voxel of wall above the pore's top
  const double threshold = 0.5 * (kAir + kMaterial);
  s.edit = [&](std::vector<double>& v) {  // voxels (20, 20, 7) and (21, 20, 7): 0.5 voxel inside the top face
    for (int x : {20, 21}) v[static_cast<std::size_t>((7 * 64 + 20) * 64 + x)] = threshold - 1500;
  };
  const Found f = search(render(s), 3.0);
  EXPECT_EQ(poreNear(f.search.pores, {20.5, 20, 7}, 2.0), nullptr) << "the dip became a pore";
  const sparse::Pore* p = poreNear(f.search.pores, {32, 32, 9.1}, 2.0);
  ASSERT_NE(p, nullptr);
  EXPECT_GT(p->significance, 5.0);  // well above the cut of 3
  // Under the surface the fitted background follows the part's edge, which takes a share of the
  // pore's deficit: its volume reads low (README: Pores, near the surface): here about a fifth,
  // the deficit summing the pore and one voxel around it (sparse/pore_candidate.cpp).
  EXPECT_GT(p->volumeVoxels, 0.15 * 4.0 / 3.0 * M_PI * 8);
  EXPECT_LT(p->volumeVoxels, 1.2 * 4.0 / 3.0 * M_PI * 8);
  EXPECT_TRUE(p->openToSurface) << "distance " << p->distanceToSurface << " volume " << p->volumeVoxels << " voxels " << p->voxels;
}

// 20 % cupping: the material at the centre is 20 % of the contrast darker than at the rim. The
// same pores at the centre and near the rim are all found, with the local material level below.
TEST(PoreSearch, CuppingSameRecallAtCentreAndRim) {
  Scene s;
  s.n = {72, 72, 72};
  s.lo = {4.5, 4.5, 4.5};
  s.hi = {67.5, 67.5, 67.5};
  s.cupping = 0.2;
  s.noise = 1200;
  s.noiseTaps = 2;
  std::vector<Vec> centre, rim;
  for (int k = 0; k < 8; ++k) {
    const double dx = (k & 1 ? 1 : -1) * 5.0, dy = (k & 2 ? 1 : -1) * 5.0, dz = (k & 4 ? 1 : -1) * 5.0;
    centre.push_back({36 + dx, 36 + dy, 36 + dz});
    rim.push_back({36 + dx * 4.2, 36 + dy * 4.2, 36 + dz * 1.6});
  }
  for (const auto& c : centre) s.pores.push_back({c, 2.0});
  for (const auto& c : rim) s.pores.push_back({c, 2.0});
  const Found f = search(render(s));
  // The noise-free material level at a point (render's cupping profile).
  auto level = [&](const Vec& c) {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) r2 += (c[a] - 36) * (c[a] - 36);
    return kMaterial - s.cupping * (kMaterial - kAir) * std::max(0.0, 1.0 - r2 / (3 * 31.5 * 31.5));
  };
  int atCentre = 0, atRim = 0;
  for (const auto* group : {&centre, &rim})
    for (const auto& c : *group) {
      const auto* p = poreNear(f.search.pores, c, 2.0);
      if (!p) continue;
      (group == &centre ? atCentre : atRim) += 1;
      EXPECT_NEAR(p->localMaterialLevel, level(c), 0.04 * (kMaterial - kAir)) << c[0] << " " << c[1] << " " << c[2];
    }
  EXPECT_EQ(atCentre, 8) << f.search.describe();
  EXPECT_EQ(atRim, 8) << f.search.describe();
  EXPECT_EQ(f.search.pores.size(), 16u) << f.search.describe();
  EXPECT_GT(level(rim[0]) - level(centre[0]), 0.05 * (kMaterial - kAir));  // the scene is cupped
}

// A pore of radius 3.5 whose top is 0.6 voxel under the surface: the blurred wall falls below
// the pore threshold, so at that threshold the pore is part of the outside air. It is still
// found, measured and marked open to the surface.
TEST(PoreSearch, PoreJoinedToTheOutsideAirByBlurIsFound) {
  Scene s;
  const Sphere pore{{32, 32, 6.5 + 0.6 + 3.5}, 3.5};
  s.pores = std::vector<Sphere>{pore};
  const sparse::Volume v = render(s);
  const Found f = search(v);
  const auto& fs = f.search.features;
  ASSERT_TRUE(fs.regions()[fs.regionOf(32, 32, 11)].touchesBorder) << "the pore should join the outside air here";
  const sparse::Pore* p = poreNear(f.search.pores, pore.c, 1.5);
  ASSERT_NE(p, nullptr) << f.search.describe();
  EXPECT_TRUE(p->openToSurface) << "distance " << p->distanceToSurface << " volume " << p->volumeVoxels << " voxels " << p->voxels;
  const double volume = 4.0 / 3.0 * M_PI * std::pow(pore.r, 3);
  EXPECT_GT(p->volumeVoxels, 0.5 * volume);  // low, as under the surface (see above)
  EXPECT_LT(p->volumeVoxels, 1.2 * volume);
  EXPECT_EQ(f.search.pores.size(), 1u);
}

// Pure correlated noise in a block with no pore at all: every candidate is false. The empirical
// null predicts how many candidates pass a cut, within a factor 2 over four noise realisations,
// and the derived cut leaves almost none.
TEST(PoreSearch, EmpiricalNullPredictsFalsePores) {
  auto scene = [](std::uint32_t seed) {
    Scene s;
    s.n = {96, 96, 64};
    s.lo = {5.5, 5.5, 5.5};
    s.hi = {90.5, 90.5, 58.5};
    s.noise = 3300;  // (material - threshold) / sigma = 3
    s.noiseTaps = 2;
    s.seed = seed;
    return s;
  };
  // Four noise realisations, the false pores and the null's predictions summed over them: one
  // realisation's count at a prediction of 10 scatters by a third (Poisson), four by a sixth.
  constexpr std::uint32_t kSeeds = 4;
  const std::array<double, 3> levels = {40.0, 20.0, 10.0};
  std::array<double, 3> predicted{}, counted{};
  for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
    const Found all = search(render(scene(seed)), -1e9);
    const auto& model = all.search.falseAlarms;
    ASSERT_GE(model.nullSignificance().size(), 50u) << all.search.describe();
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const double cut = model.cutFor(levels[k]);
      predicted[k] += model.expectedAbove(cut);
      for (const auto& p : all.search.pores) counted[k] += p.significance >= cut;
    }
  }
  for (std::size_t k = 0; k < levels.size(); ++k) {
    EXPECT_GE(counted[k], predicted[k] / 2) << "a prediction of " << levels[k] << " a scan";
    EXPECT_LE(counted[k], predicted[k] * 2) << "a prediction of " << levels[k] << " a scan";
  }
  const Scene s = scene(1);
  const Found derived = search(render(s));
  EXPECT_LE(derived.search.expectedFalsePores, 0.5 + 1e-9);
  EXPECT_LE(derived.search.pores.size(), 2u) << derived.search.describe();
}

namespace {

// The three pores, in noise correlated over two taps, that the chunk and threshold tests share.
Scene threePoresInCorrelatedNoise() {
  Scene s;
  s.noise = 1500;
  s.noiseTaps = 2;
  s.pores = std::vector<Sphere>{{{20, 24, 30}, 2.5}, {{40, 38, 22}, 4.0}, {{30, 45, 7.5 + 3.2}, 3.0}};
  return s;
}

}  // namespace

// Chunks, threads: the same pores, bit for bit.
TEST(PoreSearch, SameForChunksAndThreads) {
  const sparse::Volume v = render(threePoresInCorrelatedNoise());
  const Found whole = search(v);
  ASSERT_GE(whole.search.pores.size(), 3u);
  const auto chunks = sparse::memoryChunks(v);
  sparse::PoreSettings settings = sparse::derivePoreSettings(whole.analysis.histograms, v.scan().voxelCount());
  const sparse::PoreSearch chunked =
      sparse::searchPores(*chunks, sparse::fixedChunkPlan(v.info(), 2), whole.analysis.stats, settings);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Found serial = search(v);
  for (const sparse::PoreSearch* other : {&chunked, &serial.search}) {
    ASSERT_EQ(other->pores.size(), whole.search.pores.size());
    EXPECT_EQ(other->minSignificance, whole.search.minSignificance);
    for (std::size_t i = 0; i < other->pores.size(); ++i) {
      EXPECT_EQ(other->pores[i].voxelList, whole.search.pores[i].voxelList);
      EXPECT_EQ(other->pores[i].volume, whole.search.pores[i].volume);
      EXPECT_EQ(other->pores[i].significance, whole.search.pores[i].significance);
      EXPECT_EQ(other->pores[i].probability, whole.search.pores[i].probability);
    }
  }
}

// --threshold moves each pore's surface, not its judgement: the pores of a moved threshold are
// those of the derived one, with the same significance, the same null and cut, and larger (a
// threshold nearer the material) or smaller voxel sets and volumes.
TEST(PoreSearch, AMovedThresholdMovesTheSurfaceNotTheJudgement) {
  const sparse::Volume v = render(threePoresInCorrelatedNoise());
  const Found derived = search(v);
  ASSERT_GE(derived.search.pores.size(), 3u);
  const sparse::PoreSettings base = sparse::derivePoreSettings(derived.analysis.histograms, v.scan().voxelCount());
  const double A = base.levels.peaks[0], M = base.levels.peaks[base.levels.mainMaterial];
  for (const double fraction : {0.4, 0.6}) {
    SCOPED_TRACE(fraction);
    sparse::PoreSettings moved = base;
    sparse::setPoreThreshold(moved, A + fraction * (M - A));
    const sparse::PoreSearch m = sparse::searchPores(v, derived.analysis.stats, moved);
    EXPECT_NEAR(m.settings.pores.isoFraction, fraction, 1e-12);
    EXPECT_EQ(m.settings.pores.detectionIsoFraction, 0.5);
    EXPECT_EQ(m.minSignificance, derived.search.minSignificance);
    EXPECT_EQ(m.null.all(), derived.search.null.all());
    ASSERT_EQ(m.pores.size(), derived.search.pores.size());
    for (std::size_t i = 0; i < m.pores.size(); ++i) {
      const sparse::Pore &p = m.pores[i], &q = derived.search.pores[i];
      EXPECT_EQ(p.significance, q.significance);
      EXPECT_EQ(p.probability, q.probability);
      if (fraction > 0.5) {
        EXPECT_GE(p.voxelList.size(), q.voxelList.size());
        EXPECT_GT(p.volume, q.volume);
      } else {
        EXPECT_LE(p.voxelList.size(), q.voxelList.size());
        EXPECT_LT(p.volume, q.volume);
      }
    }
  }
}
