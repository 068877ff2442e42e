// Leaf statistics streamed at ingest (sparse/slab_stats.h) against the pass over the tree: the
// same bits for whole scans, chunk windows with halos, every integer type, partial blocks and
// spacings whose reciprocal is and is not exact.
#include "sparse/slab_stats.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume_grid.h"

using namespace ctvdb;

namespace {

template <typename T>
io::MemorySource<T> noisyScan(std::array<std::int64_t, 3> dims, std::array<double, 3> spacing, io::VoxelType type) {
  io::ScanInfo info;
  info.dims = dims;
  info.spacing = spacing;
  info.type = type;
  std::mt19937 rng(3);
  std::vector<T> v(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
        T value = static_cast<T>(rng() % 4000);
        if (x < 12 && x + 4 < dims[0]) value = 0;     // background: flat blocks (thin scans: some)
        else if (y < 9) value = static_cast<T>(1500);  // tiles
        else if ((x / 8 + y / 8 + z / 8) % 3 == 0) value = static_cast<T>(200 + x);  // smooth ramps
        v[i] = value;
      }
  return io::MemorySource<T>(info, v);
}

// The tree's statistics: a volume without streamed statistics goes through the tree pass.
sparse::LeafStats treeStats(const sparse::Volume& v) {
  sparse::Volume copy(std::make_shared<sparse::Volume::Impl>(v.impl()));
  copy.impl().streamedStats.reset();
  return sparse::computeLeafStats(copy);
}

template <typename T>
void expectStreamedEqualsTree(std::array<std::int64_t, 3> dims, std::array<double, 3> spacing, io::VoxelType type) {
  auto source = noisyScan<T>(dims, spacing, type);
  const std::int64_t layers = (dims[2] + 7) / 8;
  auto streamed = sparse::SlabStats::create(source.info(), 0, layers);
  const sparse::Volume v = sparse::ingestSlices(source, {}, 0, dims[2], streamed->hook());
  const sparse::LeafStats tree = treeStats(v);
  ASSERT_GT(tree.gradientMax, 0.0);
  const sparse::LayerStats s = streamed->finish();
  ASSERT_EQ(s.firstLayer, 0);
  ASSERT_EQ(s.layers, layers);
  EXPECT_EQ(s.minValue, tree.minValue);
  EXPECT_EQ(s.maxValue, tree.maxValue);
  EXPECT_EQ(s.maxGradient, tree.maxGradient);
  EXPECT_EQ(s.gradientMax, tree.gradientMax);

  // Windows with one layer of halo: exact for the layers they own.
  for (std::int64_t bz0 = 0; bz0 < layers; bz0 += 2) {
    const std::int64_t bz1 = std::min(layers, bz0 + 2);
    const std::int64_t w0 = std::max<std::int64_t>(0, bz0 - 1), w1 = std::min(layers, bz1 + 1);
    auto part = sparse::SlabStats::create(source.info(), w0, w1);
    sparse::ingestSlices(source, {}, w0 * 8, std::min(dims[2], w1 * 8), part->hook());
    const sparse::LayerStats p = part->finish();
    ASSERT_TRUE(p.covers(bz0, bz1)) << bz0;
    const std::int64_t perLayer = tree.blocks[0] * tree.blocks[1];
    for (std::int64_t k = 0; k < (bz1 - bz0) * perLayer; ++k) {
      const std::size_t a = static_cast<std::size_t>((bz0 - p.firstLayer) * perLayer + k);
      const std::size_t b = static_cast<std::size_t>(bz0 * perLayer + k);
      ASSERT_EQ(p.minValue[a], tree.minValue[b]);
      ASSERT_EQ(p.maxValue[a], tree.maxValue[b]);
      ASSERT_EQ(p.maxGradient[a], tree.maxGradient[b]) << "window " << w0 << ".." << w1 << " block " << b;
    }
  }
}

}  // namespace

TEST(SlabStats, UInt16EqualsTheTreePass) {
  expectStreamedEqualsTree<std::uint16_t>({45, 37, 43}, {1, 1, 1}, io::VoxelType::UInt16);
}

TEST(SlabStats, UInt8AnisotropicEqualsTheTreePass) {
  expectStreamedEqualsTree<std::uint8_t>({40, 33, 17}, {0.7, 1.3, 2.5}, io::VoxelType::UInt8);
}

TEST(SlabStats, Int16EqualsTheTreePass) {
  expectStreamedEqualsTree<std::int16_t>({33, 24, 40}, {3.2, 3.2, 1.5}, io::VoxelType::Int16);
}

TEST(SlabStats, ThinAndOddScans) {
  expectStreamedEqualsTree<std::uint16_t>({1, 20, 9}, {1, 1, 1}, io::VoxelType::UInt16);
  expectStreamedEqualsTree<std::uint16_t>({17, 1, 8}, {0.5, 0.5, 0.5}, io::VoxelType::UInt16);
  expectStreamedEqualsTree<std::uint8_t>({9, 9, 1}, {1, 1, 1}, io::VoxelType::UInt8);
}

TEST(SlabStats, LoadedScansCarryThemAndFloatDoesNot) {
  EXPECT_TRUE(sparse::SlabStats::streams(noisyScan<std::uint16_t>({8, 8, 8}, {1, 1, 1}, io::VoxelType::UInt16).info(), false));
  EXPECT_FALSE(sparse::SlabStats::streams(noisyScan<std::uint16_t>({8, 8, 8}, {1, 1, 1}, io::VoxelType::UInt16).info(), true));
  io::ScanInfo f;
  f.dims = {8, 8, 8};
  f.type = io::VoxelType::Float32;
  EXPECT_FALSE(sparse::SlabStats::streams(f, false));
  EXPECT_EQ(sparse::SlabStats::create(f, 0, 1), nullptr);
}
