// Levels of detail (sparse/lod_level.h): dims, geometry, and every voxel the rounded mean of the
// finer voxels it covers, for each storage type and odd dims; the result does not depend on the
// thread count; level 1 built window by window from chunks equals the whole-scan build bit for bit.
#include "sparse/lod_level.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "io/memory_source.h"
#include "io/phantom.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/load_scan.h"
#include "sparse/scan_chunks.h"
#include "sparse/vdb_file.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

template <typename T>
sparse::Volume randomVolume(io::VoxelType type, std::array<std::int64_t, 3> dims, std::uint32_t seed) {
  io::ScanInfo info;
  info.dims = dims;
  info.type = type;
  info.spacing = {0.5, 0.7, 0.9};
  info.origin = {1, 2, 3};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> v(0, 250), kind(0, 2);
  std::vector<T> voxels(static_cast<std::size_t>(info.voxelCount()));
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const std::int64_t x = i % dims[0], z = i / (dims[0] * dims[1]);
    voxels[i] = static_cast<T>(x < 8 && z < 8 ? 0 : (x < 16 ? 77 : v(rng) * (type == io::VoxelType::Int16 ? -3 : 1)));
  }
  (void)kind;
  io::MemorySource<T> source(info, std::move(voxels));
  return sparse::ingest(source);
}

void checkLevel(const sparse::Volume& fine) {
  const sparse::Volume coarse = sparse::buildLodLevel(fine);
  const auto& d = fine.scan().dims;
  EXPECT_EQ(coarse.scan().dims, sparse::lodDims(d, 1));
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(coarse.scan().spacing[a], 2 * fine.scan().spacing[a]);
    EXPECT_DOUBLE_EQ(coarse.scan().origin[a], fine.scan().origin[a] + 0.5 * fine.scan().spacing[a]);
  }
  EXPECT_EQ(coarse.info().storage, fine.info().storage);
  const auto& c = coarse.scan().dims;
  const bool isFloat = fine.info().storage == sparse::StorageType::Float;
  for (std::int64_t z = 0; z < c[2]; ++z)
    for (std::int64_t y = 0; y < c[1]; ++y)
      for (std::int64_t x = 0; x < c[0]; ++x) {
        double sum = 0;
        int n = 0;
        for (std::int64_t k = 2 * z; k < std::min(2 * z + 2, d[2]); ++k)
          for (std::int64_t j = 2 * y; j < std::min(2 * y + 2, d[1]); ++j)
            for (std::int64_t i = 2 * x; i < std::min(2 * x + 2, d[0]); ++i) {
              sum += fine.info().toStored(fine.value(i, j, k));
              ++n;
            }
        const double mean = sum / n;
        const double stored = coarse.info().toStored(coarse.value(x, y, z));
        if (isFloat) ASSERT_NEAR(stored, mean, 1e-3 * (1 + std::abs(mean))) << x << "," << y << "," << z;
        else ASSERT_EQ(stored, std::floor(mean + 0.5)) << x << "," << y << "," << z;
      }
}

}  // namespace

TEST(LodLevel, DimsOfLevels) {
  EXPECT_EQ(sparse::lodDims({90, 84, 1}, 0), (std::array<std::int64_t, 3>{90, 84, 1}));
  EXPECT_EQ(sparse::lodDims({90, 84, 1}, 1), (std::array<std::int64_t, 3>{45, 42, 1}));
  EXPECT_EQ(sparse::lodDims({90, 84, 3}, 3), (std::array<std::int64_t, 3>{12, 11, 1}));
}

TEST(LodLevel, EveryVoxelIsTheMeanOfTheVoxelsItCovers) {
  checkLevel(randomVolume<std::uint16_t>(io::VoxelType::UInt16, {37, 20, 19}, 1));
  checkLevel(randomVolume<std::uint8_t>(io::VoxelType::UInt8, {24, 17, 9}, 2));
  checkLevel(randomVolume<std::int16_t>(io::VoxelType::Int16, {18, 18, 11}, 3));
  checkLevel(randomVolume<float>(io::VoxelType::Float32, {21, 16, 10}, 4));
  // A coarser level of a coarser level.
  checkLevel(sparse::buildLodLevel(randomVolume<std::uint16_t>(io::VoxelType::UInt16, {33, 29, 17}, 5)));
}

TEST(LodLevel, IndependentOfTheThreadCount) {
  const sparse::Volume fine = randomVolume<std::uint16_t>(io::VoxelType::UInt16, {40, 33, 26}, 9);
  const sparse::Volume all = sparse::buildLodLevel(fine);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const sparse::Volume single = sparse::buildLodLevel(fine);
  ASSERT_EQ(all.scan().dims, single.scan().dims);
  for (std::int64_t z = 0; z < all.scan().dims[2]; ++z)
    for (std::int64_t y = 0; y < all.scan().dims[1]; ++y)
      for (std::int64_t x = 0; x < all.scan().dims[0]; ++x) ASSERT_EQ(all.value(x, y, z), single.value(x, y, z));
}

namespace {

// Every voxel, the tiles and the header of two levels.
void expectIdentical(const sparse::Volume& a, const sparse::Volume& b) {
  ASSERT_EQ(a.scan().dims, b.scan().dims);
  EXPECT_EQ(a.info().storage, b.info().storage);
  EXPECT_EQ(a.info().minValue, b.info().minValue);
  EXPECT_EQ(a.info().maxValue, b.info().maxValue);
  EXPECT_EQ(a.info().contentHash, b.info().contentHash);
  EXPECT_EQ(a.info().sourcePath, b.info().sourcePath);
  EXPECT_EQ(a.leafCount(), b.leafCount());
  EXPECT_EQ(a.tileBlockCount(), b.tileBlockCount());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.scan().spacing[i], b.scan().spacing[i]);
    EXPECT_EQ(a.scan().origin[i], b.scan().origin[i]);
  }
  const auto& d = a.scan().dims;
  for (std::int64_t z = 0; z < d[2]; ++z)
    for (std::int64_t y = 0; y < d[1]; ++y)
      for (std::int64_t x = 0; x < d[0]; ++x) ASSERT_EQ(a.value(x, y, z), b.value(x, y, z)) << x << "," << y << "," << z;
}

// A phantom whose dims are not multiples of 8 (13 block layers, the last partial), with air
// tiles and background blocks.
io::PhantomOptions oddPhantom() {
  io::PhantomOptions o;
  o.dims = {90, 84, 100};
  o.seed = 11;
  o.poreCount = 20;
  return o;
}

}  // namespace

// Level 1 built window by window from a .vdb read in chunks (1, 2, 3 and 5 block layers a chunk:
// chunks that end on odd layers, so windows are stretched) equals the whole-scan build bit for bit.
TEST(LodLevel, ChunkedFromVdbWindowsEqualsTheWholeScan) {
  test::TempDir dir;
  io::PhantomSource phantom(oddPhantom());
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(sparse::ingest(phantom), vdb, false);
  const sparse::Volume scan = sparse::loadScan(vdb);
  const sparse::Volume whole = sparse::buildLodLevel(scan);
  EXPECT_GT(whole.leafCount(), 0);
  auto file = sparse::vdbFileChunks(vdb);
  ASSERT_FALSE(file->inMemory());
  for (std::int64_t layers : {1, 2, 3, 5}) {
    SCOPED_TRACE(layers);
    const sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), layers);
    ASSERT_GT(plan.chunks.size(), 1u);
    expectIdentical(whole, sparse::buildLodLevel(*file, plan));
  }
}

// The same from chunks streamed straight from the reader (a .mhd), and from the tree in memory.
TEST(LodLevel, ChunkedFromTheReaderAndFromMemoryEqualsTheWholeScan) {
  test::TempDir dir;
  const std::string mhd = dir.file("p.mhd");
  io::writePhantom(mhd, oddPhantom());
  const sparse::Volume scan = sparse::loadScan(mhd);
  const sparse::Volume whole = sparse::buildLodLevel(scan);
  auto source = sparse::sourceChunks(mhd);
  // The header learns its range and hash in a first pass (the analysis's leaf statistics).
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(source->header().info(), 3);
  sparse::computeLeafStats(*source, plan);
  ASSERT_TRUE(source->complete());
  expectIdentical(whole, sparse::buildLodLevel(*source, plan));
  auto memory = sparse::memoryChunks(scan);
  expectIdentical(whole, sparse::buildLodLevel(*memory, sparse::fixedChunkPlan(scan.info(), 2)));
}

TEST(LodLevel, CoarserLevelCountStopsAtOneBrick) {
  EXPECT_EQ(sparse::coarserLevelCount({32, 32, 32}), 0);
  EXPECT_EQ(sparse::coarserLevelCount({33, 32, 32}), 1);
  EXPECT_EQ(sparse::coarserLevelCount({1024, 1024, 500}), 5);
  EXPECT_EQ(sparse::coarserLevelCount({100, 70, 40}), 2);
}
