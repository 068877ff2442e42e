// Levels of detail in the cache (sparse/lod_cache.h): stored beside the scan under its content
// hash, loaded back voxel for voxel, a level of other dims or another scan's is not loaded, and a
// disabled cache neither reads nor writes.
#include "sparse/lod_cache.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sparse/load_scan.h"
#include "sparse/lod_level.h"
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
