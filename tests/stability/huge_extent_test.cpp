// Hard case: a scan of more than 2^32 voxels (12000 x 12000 x 32 = 4.608e9), almost all of it
// background, so every module's index arithmetic (linear voxel and block indices, counts) runs
// past int32 and uint32 (one named test, a section per module). The tree is built directly (two
// 64 x 64 x 16 blocks of material, each with a 4^3 pore, one at the origin's end and one at the
// far corner, whose linear indices exceed 2^32), so the test needs no dense copy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "gpu/brick_atlas.h"
#include "sparse/block_table.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/pores.h"
#include "sparse/volume_grid.h"
#include "tests/gpu/gl_test_fixture.h"

namespace ctvdb {
namespace {

constexpr std::int64_t kNx = 12000, kNy = 12000, kNz = 32;
constexpr std::int64_t kVoxels = kNx * kNy * kNz;
constexpr std::uint8_t kMaterial = 200;

struct Part {
  std::int64_t x0, y0, z0;  // the material block [x0, x0+64) x [y0, y0+64) x [z0, z0+16)
  std::int64_t px, py, pz;  // the 4^3 pore [px, px+4) ...
};
// The second part sits in the far corner: its voxels' linear indices are above 2^32.
constexpr Part kParts[2] = {{100, 100, 8, 130, 131, 14}, {11904, 11900, 8, 11930, 11931, 13}};
constexpr std::int64_t kPartVoxels = 64 * 64 * 16 - 64;

const sparse::Volume& hugeVolume() {
  static const sparse::Volume volume = [] {
    sparse::initializeGrids();
    auto grid = sparse::UInt8Grid::create(0);
    for (const Part& p : kParts) {
      grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(int(p.x0), int(p.y0), int(p.z0)),
                                           openvdb::Coord(int(p.x0 + 63), int(p.y0 + 63), int(p.z0 + 15))),
                        kMaterial, true);
      for (std::int64_t z = p.pz; z < p.pz + 4; ++z)
        for (std::int64_t y = p.py; y < p.py + 4; ++y)
          for (std::int64_t x = p.px; x < p.px + 4; ++x)
            grid->tree().setValueOff(openvdb::Coord(int(x), int(y), int(z)), 0);
    }
    auto impl = std::make_shared<sparse::Volume::Impl>();
    impl->grid = grid;
    sparse::VolumeInfo& info = impl->info;
    info.scan.dims = {kNx, kNy, kNz};
    info.scan.type = io::VoxelType::UInt8;
    info.storage = sparse::StorageType::UInt8;
    info.minValue = 0;
    info.maxValue = kMaterial;
    info.contentHash = 0x12345;
    info.sourcePath = "<huge>";
    return sparse::Volume(impl);
  }();
  return volume;
}

const sparse::LeafStats& hugeStats() {
  static const sparse::LeafStats stats = sparse::computeLeafStats(hugeVolume());
  return stats;
}

void ScanIsPast2To32Voxels() {
  static_assert(kVoxels > (std::int64_t(1) << 32));
  EXPECT_EQ(hugeVolume().scan().voxelCount(), kVoxels);
  EXPECT_EQ(hugeVolume().blockCount(), 1500 * 1500 * 4);
  EXPECT_EQ(hugeVolume().value(kParts[1].x0 + 1, kParts[1].y0 + 1, kParts[1].z0 + 1), kMaterial);
  EXPECT_EQ(hugeVolume().value(kParts[1].px + 1, kParts[1].py + 1, kParts[1].pz + 1), 0);
}

void LeafStatsIndexTheFarCorner() {
  const auto& s = hugeStats();
  ASSERT_EQ(s.blocks, (std::array<std::int64_t, 3>{1500, 1500, 4}));
  ASSERT_EQ(s.size(), 1500 * 1500 * 4);
  ASSERT_EQ(static_cast<std::int64_t>(s.maxValue.size()), s.size());
  // The far part's block (linear block index past 2^23 * ...; its voxels past 2^32).
  const std::int64_t far = s.index(kParts[1].x0 / 8 + 2, kParts[1].y0 / 8 + 2, 1);
  EXPECT_EQ(s.minValue[far], kMaterial);
  EXPECT_EQ(s.maxValue[far], kMaterial);
  const std::int64_t farPore = s.index(kParts[1].px / 8, kParts[1].py / 8, kParts[1].pz / 8);
  EXPECT_EQ(s.minValue[farPore], 0);
  EXPECT_EQ(s.maxValue[farPore], kMaterial);
  EXPECT_GT(s.maxGradient[farPore], 0);
  EXPECT_EQ(s.maxValue[s.size() - 1], 0);  // background in the last block
  // Central differences across a 0 | 200 step: at most 100 per axis, sqrt(3) * 100 at a corner.
  EXPECT_GE(s.gradientMax, 100.0);
  EXPECT_LE(s.gradientMax, 100.0 * std::sqrt(3.0) + 1e-9);
  std::int64_t materialBlocks = 0;
  for (std::int64_t b = 0; b < s.size(); ++b) materialBlocks += s.maxValue[b] == kMaterial;
  std::int64_t want = 0;  // the leaves each part's box touches (the boxes are not leaf-aligned)
  for (const Part& p : kParts)
    want += ((p.x0 + 63) / 8 - p.x0 / 8 + 1) * ((p.y0 + 63) / 8 - p.y0 / 8 + 1) * ((p.z0 + 15) / 8 - p.z0 / 8 + 1);
  EXPECT_EQ(materialBlocks, want);
}

void HistogramCountsPast2To32() {
  const auto h = sparse::computeHistograms(hugeVolume(), hugeStats().gradientMax);
  std::uint64_t total = 0;
  for (auto c : h.density) total += c;
  EXPECT_EQ(total, static_cast<std::uint64_t>(kVoxels));
  // Bin 0 (air and pores) holds more than 2^32 voxels, counted exactly.
  EXPECT_EQ(h.density[0], static_cast<std::uint64_t>(kVoxels - 2 * kPartVoxels));
  EXPECT_GT(h.density[0], std::uint64_t(1) << 32);
  EXPECT_EQ(h.density[255], static_cast<std::uint64_t>(2 * kPartVoxels));
  std::uint64_t total2 = 0;
  for (auto c : h.densityGradient) total2 += c;
  EXPECT_EQ(total2, static_cast<std::uint64_t>(kVoxels));
  EXPECT_GT(h.at(0, 0), std::uint64_t(1) << 32);
}

void BlockTableCoordsRoundTrip() {
  const auto& grid = static_cast<const sparse::UInt8Grid&>(*hugeVolume().impl().grid);
  const sparse::BlockTable<sparse::UInt8Tree> table(grid.tree(), hugeVolume().scan().dims);
  ASSERT_EQ(table.size(), 1500 * 1500 * 4);
  const std::int64_t last = table.size() - 1;
  EXPECT_EQ(table.coords(last), (std::array<std::int64_t, 3>{1499, 1499, 3}));
  EXPECT_EQ(table.coordsZFastest(last), (std::array<std::int64_t, 3>{1499, 1499, 3}));
  const auto c = table.coords(table.index(1490, 1488, 2));
  EXPECT_EQ(c, (std::array<std::int64_t, 3>{1490, 1488, 2}));
  const auto& pore = table.at(kParts[1].px / 8, kParts[1].py / 8, kParts[1].pz / 8);
  ASSERT_NE(pore.leaf, nullptr);
  EXPECT_EQ(table.voxel(pore, kParts[1].px % 8, kParts[1].py % 8, kParts[1].pz % 8), 0);
  const auto& inside = table.at(kParts[1].x0 / 8 + 1, kParts[1].y0 / 8 + 1, 1);
  EXPECT_EQ(table.voxel(inside, 3, 3, 3), kMaterial);
}

const sparse::FeatureSize& hugeFeatures() {
  static const sparse::FeatureSize fs = [] {
    sparse::FeatureSizeOptions o;
    o.thresholds = {100.0};
    o.minSize = 3;
    o.maxSize = 10240;
    return sparse::computeFeatureSize(hugeVolume(), hugeStats(), o);
  }();
  return fs;
}

void FeatureSizeRegionsAndSizes() {
  const auto& fs = hugeFeatures();
  // The outside air (one region through every block), two parts, two pores.
  std::int64_t sum = 0;
  int pores = 0, parts = 0, outside = 0;
  for (const auto& r : fs.regions()) {
    sum += r.size;
    if (r.materialClass == 1) {
      ++parts;
      EXPECT_EQ(r.size, kPartVoxels);
    } else if (!r.touchesBorder) {
      ++pores;
      EXPECT_EQ(r.size, 64);
    } else {
      ++outside;
      EXPECT_EQ(r.size, kVoxels - 2 * kPartVoxels - 128);
    }
  }
  EXPECT_EQ(sum, kVoxels);
  EXPECT_EQ(parts, 2);
  EXPECT_EQ(pores, 2);
  EXPECT_EQ(outside, 1);
  EXPECT_EQ(fs.featureSize(kParts[1].px + 2, kParts[1].py + 2, kParts[1].pz + 2), 64.0f);
  EXPECT_EQ(fs.featureSize(kNx - 1, kNy - 1, kNz - 1), sparse::kTooBig);
  std::uint64_t histTotal = 0;
  for (auto c : fs.histogram()) histTotal += c;
  EXPECT_EQ(histTotal, static_cast<std::uint64_t>(kVoxels));
}

void PoresFoundAndMeasuredAtTheFarCorner() {
  sparse::PoreOptions o;
  o.airLevel = 0;
  o.materialLevel = kMaterial;
  const auto pores = sparse::findPores(hugeVolume(), hugeFeatures(), o);
  ASSERT_EQ(pores.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Part& p = kParts[i];
    EXPECT_EQ(pores[i].voxels, 64);
    EXPECT_DOUBLE_EQ(pores[i].centroidIndex[0], p.px + 1.5);
    EXPECT_DOUBLE_EQ(pores[i].centroidIndex[1], p.py + 1.5);
    EXPECT_DOUBLE_EQ(pores[i].centroidIndex[2], p.pz + 1.5);
    EXPECT_EQ(pores[i].bboxMin, (std::array<std::int64_t, 3>{p.px, p.py, p.pz}));
    EXPECT_EQ(pores[i].bboxMax, (std::array<std::int64_t, 3>{p.px + 3, p.py + 3, p.pz + 3}));
    EXPECT_NEAR(pores[i].volumeVoxels, 64.0, 1e-9);
    EXPECT_TRUE(std::isfinite(pores[i].distanceToSurface));
    EXPECT_GT(pores[i].distanceToSurface, 0.0);
  }
}

void LhTracesOnlyTheParts() {
  sparse::LhOptions o;
  o.homogeneityThreshold = 10.0;
  const auto lh = sparse::computeLh(hugeVolume(), o);
  EXPECT_GT(lh.tracedVoxels(), 0);
  EXPECT_LT(lh.tracedVoxels(), 2 * 64 * 64 * 16);
  std::uint64_t total = 0;
  for (auto c : lh.histogram()) total += c;
  EXPECT_EQ(total, static_cast<std::uint64_t>(kVoxels));
  // Inside the far pore's wall: a boundary voxel traces to air on one side, material on the other.
  const std::int64_t x = kParts[1].px - 1, y = kParts[1].py + 1, z = kParts[1].pz + 1;
  EXPECT_EQ(lh.first(x, y, z), kMaterial);
  EXPECT_EQ(lh.second(x, y, z), 0.0);
  EXPECT_EQ(lh.first(kNx - 1, kNy - 1, kNz - 1), 0.0);
}

// One process for every module: under ctest each TEST is a process of its own, and each would
// build the scan's leaf statistics and feature size again.
TEST(HugeExtent, EveryModulePast2To32Voxels) {
  {
    SCOPED_TRACE("ScanIsPast2To32Voxels");
    ScanIsPast2To32Voxels();
  }
  {
    SCOPED_TRACE("LeafStatsIndexTheFarCorner");
    LeafStatsIndexTheFarCorner();
  }
  {
    SCOPED_TRACE("HistogramCountsPast2To32");
    HistogramCountsPast2To32();
  }
  {
    SCOPED_TRACE("BlockTableCoordsRoundTrip");
    BlockTableCoordsRoundTrip();
  }
  {
    SCOPED_TRACE("FeatureSizeRegionsAndSizes");
    FeatureSizeRegionsAndSizes();
  }
  {
    SCOPED_TRACE("PoresFoundAndMeasuredAtTheFarCorner");
    PoresFoundAndMeasuredAtTheFarCorner();
  }
  {
    SCOPED_TRACE("LhTracesOnlyTheParts");
    LhTracesOnlyTheParts();
  }
}

class HugeExtentGl : public gpu::GlContextTest {};

TEST_F(HugeExtentGl, BrickAtlasPageTableCoversTheFarCorner) {
  gpu::BrickAtlas atlas(hugeVolume(), 32);
  EXPECT_EQ(atlas.leaves(), (std::array<int, 3>{1500, 1500, 4}));
  EXPECT_EQ(atlas.bricks(), (std::array<int, 3>{375, 375, 1}));
  const auto& s = hugeStats();
  std::vector<std::uint8_t> active(static_cast<std::size_t>(s.size()), 0);
  std::int64_t want = 0;
  for (std::int64_t b = 0; b < s.size(); ++b)
    if (s.maxValue[b] > 0) {
      active[b] = 1;
      ++want;
    }
  atlas.update(active);
  EXPECT_EQ(atlas.stats().activeLeaves, want);
  // Each part's 64 x 64 x 16 box lies in one or two bricks of 32^3 per axis: 3 x 3 bricks for the
  // near part (100..163 spans bricks 3..5), 3 x 3 for the far one (11904..11967: 372..373, 11900: 371..373).
  EXPECT_EQ(atlas.stats().activeBricks, 3 * 3 + 2 * 3);
  EXPECT_EQ(atlas.stats().residentBricks, atlas.stats().activeBricks);
}

}  // namespace
}  // namespace ctvdb
