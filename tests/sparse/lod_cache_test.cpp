// Levels of detail in the cache (sparse/lod_cache.h): stored beside the scan under its content
// hash, loaded back voxel for voxel, a level of other dims or another scan's is not loaded, and a
// disabled cache neither reads nor writes. The analysis (sparse/scan_cache.h) stores every level on a
// miss, whole or chunked, and a corrupt or mismatched level is ignored and rebuilt.
#include "sparse/lod_cache.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sparse/load_scan.h"
#include "sparse/lod_level.h"
#include "sparse/scan_cache.h"
#include "sparse/scan_chunks.h"
#include "sparse/vdb_file.h"
#include "tests/test_support.h"

using namespace ctvdb;
using namespace ctvdb::test;

TEST(LodCache, StoresAndLoadsLevelsBesideTheScan) {
  TempDir dir;
  const auto v = rampVolume(40, 30, 20);
  const std::string path = dir.file("ramp_40x30x20_uint16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  const sparse::Volume scan = sparse::loadScan(path);
  const sparse::ScanCache cache;
  EXPECT_FALSE(sparse::loadLodLevel(cache, scan, 1));
  EXPECT_TRUE(sparse::loadLodLevels(cache, scan).empty());
  const sparse::Volume l1 = sparse::buildLodLevel(scan), l2 = sparse::buildLodLevel(l1);
  const std::string written = sparse::storeLodLevel(cache, scan, 1, l1);
  ASSERT_EQ(written, sparse::lodCachePaths(scan, 1)[0]);
  EXPECT_TRUE(std::filesystem::is_regular_file(written));
  const auto back = sparse::loadLodLevel(cache, scan, 1);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->scan().dims, l1.scan().dims);
  for (std::int64_t z = 0; z < l1.scan().dims[2]; ++z)
    for (std::int64_t y = 0; y < l1.scan().dims[1]; ++y)
      for (std::int64_t x = 0; x < l1.scan().dims[0]; ++x) ASSERT_EQ(back->value(x, y, z), l1.value(x, y, z));
  // Level 2 is not there yet; a level-1 file copied into level 2's place has the wrong dims.
  EXPECT_EQ(sparse::loadLodLevels(cache, scan).size(), 1u);
  std::filesystem::copy_file(written, sparse::lodCachePaths(scan, 2)[0]);
  EXPECT_FALSE(sparse::loadLodLevel(cache, scan, 2));
  std::filesystem::remove(sparse::lodCachePaths(scan, 2)[0]);
  sparse::storeLodLevel(cache, scan, 2, l2);
  EXPECT_EQ(sparse::loadLodLevels(cache, scan).size(), 2u);
  // Another scan in the same place (other content): its hash differs, nothing is loaded.
  auto w = v;
  w[100] += 7;
  writeBytes(path, w.data(), w.size() * 2);
  const sparse::Volume changed = sparse::loadScan(path);
  EXPECT_FALSE(sparse::loadLodLevel(cache, changed, 1));
  // A disabled cache (--no-cache).
  const sparse::ScanCache off(false);
  EXPECT_FALSE(sparse::loadLodLevel(off, scan, 1));
  EXPECT_TRUE(sparse::storeLodLevel(off, scan, 1, l1).empty());
}

namespace {

void expectSameVoxels(const sparse::Volume& a, const sparse::Volume& b) {
  ASSERT_EQ(a.scan().dims, b.scan().dims);
  ASSERT_EQ(a.info().storage, b.info().storage);
  const auto& d = a.scan().dims;
  for (std::int64_t z = 0; z < d[2]; ++z)
    for (std::int64_t y = 0; y < d[1]; ++y)
      for (std::int64_t x = 0; x < d[0]; ++x) ASSERT_EQ(a.value(x, y, z), b.value(x, y, z)) << x << "," << y << "," << z;
}

std::filesystem::file_time_type mtime(const std::string& path) { return std::filesystem::last_write_time(path); }

// A 100 x 70 x 40 ramp: levels 1 (50 x 35 x 20, 4 bricks) and 2 (25 x 18 x 10, one brick).
std::string writeRamp(const TempDir& dir) {
  const auto v = rampVolume(100, 70, 40);
  const std::string path = dir.file("ramp_100x70x40_uint16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}

}  // namespace

// The analysis builds and stores every coarser level (down to one brick) that is not cached yet,
// on a miss or a hit; levels already there are not built again; --no-lod (ScanCache(true, false))
// and --no-cache store none.
TEST(LodCache, TheAnalysisStoresEveryLevel) {
  TempDir dir;
  const sparse::Volume scan = sparse::loadScan(writeRamp(dir));
  ASSERT_EQ(sparse::coarserLevelCount(scan.scan().dims), 2);
  const sparse::ScanAnalysis off = sparse::analyzeScan(scan, sparse::ScanCache(false));
  EXPECT_EQ(off.levelsStored, 0);
  const sparse::ScanAnalysis noLod = sparse::analyzeScan(scan, sparse::ScanCache(true, false));
  EXPECT_EQ(noLod.levelsStored, 0);
  EXPECT_TRUE(sparse::loadLodLevels(sparse::ScanCache(), scan).empty());
  // The analysis is cached now, the levels not: a hit builds the missing levels.
  const sparse::ScanAnalysis first = sparse::analyzeScan(scan, sparse::ScanCache());
  EXPECT_TRUE(first.fromCache);
  EXPECT_EQ(first.levelsStored, 2);
  const auto levels = sparse::loadLodLevels(sparse::ScanCache(), scan);
  ASSERT_EQ(levels.size(), 2u);
  const sparse::Volume l1 = sparse::buildLodLevel(scan);
  expectSameVoxels(levels[0], l1);
  expectSameVoxels(levels[1], sparse::buildLodLevel(l1));
  EXPECT_FALSE(sparse::loadLodLevel(sparse::ScanCache(), scan, 3));  // no level below one brick
  const auto stamp = mtime(sparse::lodCachePaths(scan, 1)[0]);
  const sparse::ScanAnalysis second = sparse::analyzeScan(scan, sparse::ScanCache());
  EXPECT_TRUE(second.fromCache);
  EXPECT_EQ(second.levelsStored, 0);
  // A miss of the analysis with the levels still there does not build them again.
  std::filesystem::remove(first.cachePath);
  const sparse::ScanAnalysis third = sparse::analyzeScan(scan, sparse::ScanCache());
  EXPECT_FALSE(third.fromCache);
  EXPECT_EQ(third.levelsStored, 0);
  EXPECT_EQ(mtime(sparse::lodCachePaths(scan, 1)[0]), stamp);
}

// A corrupt level and one of the wrong dims are not loaded, and the next analysis rebuilds them.
TEST(LodCache, ACorruptOrMismatchedLevelIsIgnoredAndRebuilt) {
  TempDir dir;
  const sparse::Volume scan = sparse::loadScan(writeRamp(dir));
  const sparse::ScanAnalysis first = sparse::analyzeScan(scan, sparse::ScanCache());
  ASSERT_EQ(first.levelsStored, 2);
  const std::string l1 = sparse::lodCachePaths(scan, 1)[0], l2 = sparse::lodCachePaths(scan, 2)[0];
  writeText(l1, "not a vdb file");
  std::filesystem::remove(l2);
  std::filesystem::copy_file(sparse::lodCachePaths(scan, 1)[0], l2);  // garbage in level 2's place too
  EXPECT_FALSE(sparse::loadLodLevel(sparse::ScanCache(), scan, 1));
  EXPECT_TRUE(sparse::loadLodLevels(sparse::ScanCache(), scan).empty());
  std::filesystem::remove(first.cachePath);
  EXPECT_EQ(sparse::analyzeScan(scan, sparse::ScanCache()).levelsStored, 2);
  ASSERT_EQ(sparse::loadLodLevels(sparse::ScanCache(), scan).size(), 2u);
  expectSameVoxels(*sparse::loadLodLevel(sparse::ScanCache(), scan, 1), sparse::buildLodLevel(scan));
  // Level 1 stored in level 2's place: the wrong dims, ignored and rebuilt.
  std::filesystem::remove(l2);
  std::filesystem::copy_file(l1, l2);
  EXPECT_FALSE(sparse::loadLodLevel(sparse::ScanCache(), scan, 2));
  std::filesystem::remove(first.cachePath);
  EXPECT_EQ(sparse::analyzeScan(scan, sparse::ScanCache()).levelsStored, 1);
  ASSERT_TRUE(sparse::loadLodLevel(sparse::ScanCache(), scan, 2));
  EXPECT_EQ(sparse::loadLodLevel(sparse::ScanCache(), scan, 2)->scan().dims, sparse::lodDims(scan.scan().dims, 2));
}

// The out-of-core analysis (a .vdb in chunks) stores the same levels as the whole-scan one.
TEST(LodCache, TheChunkedAnalysisStoresTheSameLevels) {
  TempDir dir;
  const sparse::Volume ramp = sparse::loadScan(writeRamp(dir));
  const std::string vdb = dir.file("ramp.vdb");
  sparse::writeVolumeVdb(ramp, vdb, false);
  auto file = sparse::vdbFileChunks(vdb);
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), 1);
  ASSERT_GT(plan.chunks.size(), 1u);
  const sparse::ScanAnalysis a = sparse::analyzeScan(*file, plan, sparse::ScanCache());
  EXPECT_EQ(a.levelsStored, 2);
  const sparse::Volume scan = sparse::loadScan(vdb);
  const auto levels = sparse::loadLodLevels(sparse::ScanCache(), scan);
  ASSERT_EQ(levels.size(), 2u);
  const sparse::Volume l1 = sparse::buildLodLevel(scan);
  expectSameVoxels(levels[0], l1);
  expectSameVoxels(levels[1], sparse::buildLodLevel(l1));
}
