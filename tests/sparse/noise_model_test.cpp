// The noise model (sparse/noise_model.h): sigma and the autocorrelation of white and of blurred
// noise in homogeneous material, a gradient that does not count as noise, the local map, and
// results that do not depend on chunks or threads.
#include "sparse/noise_model.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/material_levels.h"
#include "sparse/scan_cache.h"
#include "sparse/vdb_file.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

constexpr std::int64_t kN = 64;
constexpr double kAir = 2000, kMaterial = 22000;

struct Scan {
  sparse::Volume volume;
  sparse::ScanAnalysis analysis;
  sparse::MaterialLevels levels;
};

// A cube of material (air outside a 4-voxel margin) with Gaussian noise of `sigma`, box-filtered
// along x over `taps` voxels (sigma is the filtered noise's), plus `gradient` grey values per
// voxel along z.
Scan noisyCube(double sigma, int taps, double gradient, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::int64_t n = kN + taps;
  std::vector<double> white(static_cast<std::size_t>(n * kN * kN));
  for (double& w : white) w = normal(rng);
  std::vector<std::uint16_t> v(static_cast<std::size_t>(kN * kN * kN));
  const double scale = sigma * std::sqrt(static_cast<double>(taps)) / taps;
  for (std::int64_t z = 0; z < kN; ++z)
    for (std::int64_t y = 0; y < kN; ++y)
      for (std::int64_t x = 0; x < kN; ++x) {
        double noise = 0;
        for (int t = 0; t < taps; ++t) noise += white[static_cast<std::size_t>((z * kN + y) * n + x + t)];
        const bool inside = x >= 4 && y >= 4 && z >= 4 && x < kN - 4 && y < kN - 4 && z < kN - 4;
        const double value = (inside ? kMaterial + gradient * (z - kN / 2) : kAir) + scale * noise;
        v[static_cast<std::size_t>((z * kN + y) * kN + x)] =
            static_cast<std::uint16_t>(std::clamp<long>(std::lround(value), 0, 65535));
      }
  io::ScanInfo info;
  info.dims = {kN, kN, kN};
  info.type = io::VoxelType::UInt16;
  io::MemorySource<std::uint16_t> source(info, std::move(v));
  Scan s;
  s.volume = sparse::ingest(source);
  s.analysis = sparse::analyzeScan(s.volume, sparse::ScanCache(false));
  s.levels = sparse::findMaterialLevels(s.analysis.histograms);
  return s;
}

}  // namespace

TEST(NoiseModel, WhiteNoiseSigmaAndNoCorrelation) {
  const Scan s = noisyCube(900, 1, 0);
  const sparse::NoiseModel m = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
  ASSERT_EQ(m.measuredBlocks, 64);  // the 4^3 blocks whose 26 neighbours are material too
  EXPECT_NEAR(m.sigma, 900, 900 * 0.03);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.autocorrelation[a][1], 0.0, 0.05) << "axis " << a;
  EXPECT_LT(m.correlationVolume, 1.2);
  EXPECT_FALSE(m.blocksByMean);  // far from the ISO levels: every voxel of a block tells
}

TEST(NoiseModel, NoiseThatCrossesTheIsoLevelsIsStillMeasured) {
  // sigma 0.4 of the air-material gap: every block of the cube holds a voxel below the voxel
  // test's lower bound (air + 10 % of the gap, 2.5 sigma below the material), so that test keeps
  // no block at all and the scan would have no noise model. Chosen by their means and trends, the
  // blocks measure the noise put in.
  const Scan s = noisyCube(8000, 1, 0);
  const sparse::NoiseModel m = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
  EXPECT_TRUE(m.blocksByMean) << s.levels.describe();
  EXPECT_GE(m.measuredBlocks, 150);  // of the 216 blocks wholly inside the cube
  EXPECT_NEAR(m.sigma, 8000, 8000 * 0.03);
  EXPECT_NEAR(m.level, kMaterial, 200);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.autocorrelation[a][1], 0.0, 0.05) << "axis " << a;
}

TEST(NoiseModel, BlurredNoiseIsCorrelatedAlongItsAxis) {
  // A 3-tap box along x: rho_x(1) = 2/3, rho_x(2) = 1/3, so 3 voxels per independent sample.
  // The mean and trend removed in each 8^3 block bias the lags down by about 1/8.
  const Scan s = noisyCube(900, 3, 0);
  const sparse::NoiseModel m = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
  EXPECT_NEAR(m.sigma, 900, 900 * 0.05);
  EXPECT_NEAR(m.autocorrelation[0][1], 2.0 / 3.0, 0.12);
  EXPECT_NEAR(m.autocorrelation[0][2], 1.0 / 3.0, 0.12);
  EXPECT_NEAR(m.autocorrelation[1][1], 0.0, 0.05);
  EXPECT_NEAR(m.autocorrelation[2][1], 0.0, 0.05);
  EXPECT_GT(m.correlationVolume, 2.0);
  EXPECT_LT(m.correlationVolume, 3.5);
  EXPECT_DOUBLE_EQ(m.independentSamples(m.correlationVolume * 10), 10.0);
  EXPECT_DOUBLE_EQ(m.independentSamples(1), 1.0);
}

TEST(NoiseModel, AGradientIsNotNoise) {
  // 40 grey values a voxel along z (cupping, beam hardening): 280 across a block, far above the
  // noise of 300, yet the block's linear trend is removed before the noise is measured.
  const Scan s = noisyCube(300, 1, 40);
  const sparse::NoiseModel m = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
  EXPECT_NEAR(m.sigma, 300, 300 * 0.05);
  EXPECT_NEAR(m.autocorrelation[2][1], 0.0, 0.05);
}

TEST(NoiseModel, LocalSigmaAndFallback) {
  const Scan s = noisyCube(900, 1, 0);
  const sparse::NoiseModel m = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
  EXPECT_NEAR(m.sigmaAt({32, 32, 32}, 1.0), 900, 900 * 0.06);
  const sparse::NoiseModel none;
  EXPECT_EQ(none.sigmaAt({1, 2, 3}, 123.0), 123.0);
}

TEST(NoiseModel, SameForChunksAndThreads) {
  // Blocks chosen by their voxels (sigma 900) and by their means (sigma 8000).
  for (const double sigma : {900.0, 8000.0}) {
    const Scan s = noisyCube(sigma, 3, 10);
    const sparse::NoiseModel whole = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
    EXPECT_EQ(whole.blocksByMean, sigma > 1000);
    const auto chunks = sparse::memoryChunks(s.volume);
    for (std::int64_t layers : {1, 3}) {
      const sparse::NoiseModel chunked =
          sparse::measureNoise(*chunks, sparse::fixedChunkPlan(s.volume.info(), layers), s.analysis.stats, s.levels);
      EXPECT_EQ(chunked.sigma, whole.sigma) << "sigma " << sigma;
      EXPECT_EQ(chunked.level, whole.level);
      EXPECT_EQ(chunked.autocorrelation, whole.autocorrelation);
      EXPECT_EQ(chunked.tileSigma, whole.tileSigma);
    }
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const sparse::NoiseModel serial = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
    EXPECT_EQ(serial.sigma, whole.sigma) << "sigma " << sigma;
    EXPECT_EQ(serial.correlationVolume, whole.correlationVolume);
  }
}

// Out of core (a .vdb read with delayed loading, which has been read through), the lattice's
// blocks are read in windows of just those blocks, a plan's window at a time: the same model.
TEST(NoiseModel, OutOfCoreWindowsOfTheLatticesBlocksMeasureTheSame) {
  for (const double sigma : {900.0, 8000.0}) {  // blocks chosen by their voxels, and by their means
    const Scan s = noisyCube(sigma, 3, 10);
    const sparse::NoiseModel whole = sparse::measureNoise(s.volume, s.analysis.stats, s.levels);
    ASSERT_GT(whole.measuredBlocks, 40);
    test::TempDir dir;
    sparse::writeVolumeVdb(s.volume, dir.file("cube.vdb"), false);
    auto file = sparse::vdbFileChunks(dir.file("cube.vdb"));
    ASSERT_TRUE(file->complete());
    // A window of 20 blocks: several windows for the lattice's blocks.
    sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), 1);
    plan.windowBytes = 20 * sparse::windowBytesPerBlock(file->header().info());
    const sparse::NoiseModel chunked = sparse::measureNoise(*file, plan, s.analysis.stats, s.levels);
    EXPECT_EQ(chunked.measuredBlocks, whole.measuredBlocks);
    EXPECT_EQ(chunked.sigma, whole.sigma);
    EXPECT_EQ(chunked.level, whole.level);
    EXPECT_EQ(chunked.autocorrelation, whole.autocorrelation);
    EXPECT_EQ(chunked.tileSigma, whole.tileSigma);
  }
}
