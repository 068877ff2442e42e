// Ingest's fast paths (sparse/block_transpose.h, sparse/slab_pipeline.h) against plain loops:
// the same bytes, every voxel where it belongs, whatever the threads.
#include "sparse/ingest.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/block_selection.h"
#include "sparse/block_transpose.h"

using namespace ctvdb;

namespace {

template <typename SrcT, typename ValueT>
void expectTransposeMatchesPlainLoop() {
  const std::int64_t nx = 27, ny = 19;  // x0 = 3: rows that are not 16-byte aligned
  std::mt19937 rng(11);
  std::vector<SrcT> slab(static_cast<std::size_t>(nx * ny * 8));
  for (int trial = 0; trial < 50; ++trial) {
    for (auto& v : slab) v = static_cast<SrcT>(rng());
    if (trial == 1) std::fill(slab.begin(), slab.end(), std::numeric_limits<SrcT>::lowest());
    if (trial == 2) std::fill(slab.begin(), slab.end(), std::numeric_limits<SrcT>::max());
    if (trial == 3) slab[(5 * ny + 9) * nx + 7] = std::numeric_limits<SrcT>::max();  // one extreme voxel
    const std::int64_t x0 = 3 + trial % 5, y0 = 2 + trial % 3;
    ValueT fast[512], plain[512];
    ValueT lo = 0, hi = 0, plainLo = 1, plainHi = 1;
    sparse::transposeBlock(slab.data(), nx, ny, x0, y0, fast, &lo, &hi);
    sparse::transposeBlockPortable(slab.data(), nx, ny, x0, y0, plain, &plainLo, &plainHi);
    ASSERT_EQ(std::vector<ValueT>(fast, fast + 512), std::vector<ValueT>(plain, plain + 512)) << "trial " << trial;
    ASSERT_EQ(lo, plainLo) << "trial " << trial;
    ASSERT_EQ(hi, plainHi) << "trial " << trial;
    // And the plain loop against the definition: voxel (x, y, z) of the block at x * 64 + y * 8 + z.
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
          ASSERT_EQ(plain[(x << 6) | (y << 3) | z],
                    (sparse::storedBits<SrcT, ValueT>(slab[(z * ny + y0 + y) * nx + x0 + x])));
  }
}

template <typename T>
io::MemorySource<T> scanOf(std::array<std::int64_t, 3> dims, io::VoxelType type, std::vector<T>* voxels) {
  io::ScanInfo info;
  info.dims = dims;
  info.type = type;
  std::mt19937 rng(5);
  voxels->resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
        T v = static_cast<T>(rng());                 // noise: leaves
        if (x < 16 && y < 16) v = 0;                  // exact zero: background
        else if (x < 16 && y >= 16) v = static_cast<T>(77);  // constant: tiles
        (*voxels)[i] = v;
      }
  return io::MemorySource<T>(info, *voxels);
}

template <typename T>
void expectEveryVoxelStored(std::array<std::int64_t, 3> dims, io::VoxelType type) {
  std::vector<T> voxels;
  auto source = scanOf<T>(dims, type, &voxels);
  const sparse::Volume volume = sparse::ingest(source);
  std::size_t i = 0;
  double lo = 1e300, hi = -1e300;
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
        ASSERT_EQ(volume.value(x, y, z), static_cast<double>(voxels[i])) << x << " " << y << " " << z;
        lo = std::min(lo, static_cast<double>(voxels[i]));
        hi = std::max(hi, static_cast<double>(voxels[i]));
      }
  EXPECT_EQ(volume.info().minValue, lo);
  EXPECT_EQ(volume.info().maxValue, hi);
  EXPECT_GT(volume.tileBlockCount(), 0);
  EXPECT_LT(volume.leafCount() + volume.tileBlockCount(), volume.blockCount());  // the background is not stored
}

}  // namespace

TEST(Ingest, TransposedBlocksMatchThePlainLoop) {
  expectTransposeMatchesPlainLoop<std::uint8_t, std::uint8_t>();
  expectTransposeMatchesPlainLoop<std::uint16_t, std::uint16_t>();
  expectTransposeMatchesPlainLoop<std::int16_t, std::uint16_t>();
}

TEST(Ingest, EveryVoxelStoredFullAndPartialBlocks) {
  expectEveryVoxelStored<std::uint8_t>({40, 32, 24}, io::VoxelType::UInt8);
  expectEveryVoxelStored<std::uint8_t>({37, 29, 19}, io::VoxelType::UInt8);
  expectEveryVoxelStored<std::uint16_t>({41, 33, 26}, io::VoxelType::UInt16);
  expectEveryVoxelStored<std::int16_t>({32, 40, 17}, io::VoxelType::Int16);
}

TEST(Ingest, SameTreeWhateverTheThreads) {
  std::vector<std::uint16_t> voxels;
  auto source = scanOf<std::uint16_t>({48, 40, 70}, io::VoxelType::UInt16, &voxels);
  sparse::Volume one, many;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = sparse::ingest(source);
  }
  many = sparse::ingest(source);
  EXPECT_EQ(one.info().contentHash, many.info().contentHash);
  EXPECT_NE(one.info().contentHash, 0u);
  EXPECT_EQ(one.leafCount(), many.leafCount());
  EXPECT_EQ(one.tileBlockCount(), many.tileBlockCount());
  EXPECT_EQ(one.memoryBytes(), many.memoryBytes());
  for (std::int64_t z = 0; z < 70; z += 3)
    for (std::int64_t y = 0; y < 40; ++y)
      for (std::int64_t x = 0; x < 48; ++x) ASSERT_EQ(one.value(x, y, z), many.value(x, y, z));
}

// Ingest with a selection builds the selected blocks, with the voxels a whole ingest stores, and
// leaves the other blocks out (background); the value range is that of the blocks built.
TEST(Ingest, ASelectionBuildsOnlyItsBlocks) {
  const std::array<std::int64_t, 3> dims{40, 36, 29};
  std::vector<std::uint16_t> voxels;
  auto source = scanOf<std::uint16_t>(dims, io::VoxelType::UInt16, &voxels);
  const sparse::Volume whole = sparse::ingest(source);
  sparse::BlockSelection only(5, 5, 1, 4);
  only.addBox({20, 17, 9}, {35, 30, 17});  // blocks x 2..4, y 2..3, z 1..2: noise, leaves
  only.addBox({0, 0, 24}, {7, 7, 28});     // block (0, 0, 3): zero, background
  const sparse::Volume part = sparse::ingestSlices(source, {}, 8, 29, {}, nullptr, &only);
  EXPECT_EQ(part.leafCount(), 3 * 2 * 2);
  double lo = 1e300, hi = -1e300;
  for (std::int64_t z = 8; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x) {
        const bool selected = only.contains(x / 8, y / 8, z / 8);
        ASSERT_EQ(part.value(x, y, z), selected ? whole.value(x, y, z) : 0.0) << x << " " << y << " " << z;
        if (selected) {
          lo = std::min(lo, whole.value(x, y, z));
          hi = std::max(hi, whole.value(x, y, z));
        }
      }
  EXPECT_EQ(part.info().minValue, lo);
  EXPECT_EQ(part.info().maxValue, hi);
}
