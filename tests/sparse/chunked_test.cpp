// Out-of-core preprocessing (sparse/scan_chunks.h): leaf statistics, histograms, feature size
// and pores computed chunk by chunk, over a .vdb read with delayed loading and over the tree in
// memory, equal one whole pass, bit for bit; the chunk planner keeps windows within the budget.
#include "sparse/scan_chunks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/input_error.h"
#include "io/phantom.h"
#include "sparse/block_selection.h"
#include "sparse/block_table.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/histogram_csv.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/load_scan.h"
#include "sparse/pore_defaults.h"
#include "sparse/pore_export.h"
#include "sparse/pores.h"
#include "sparse/scan_cache.h"
#include "sparse/slab_pipeline.h"
#include "sparse/vdb_file.h"
#include "sparse/volume_grid.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

// A phantom whose dims are not multiples of 8, so the last block layer, row and column are
// partial, with pores near chunk faces at every chunk thickness tried.
io::PhantomOptions phantomOptions() {
  io::PhantomOptions o;
  o.dims = {90, 84, 100};
  o.seed = 7;
  o.poreCount = 40;
  return o;
}

sparse::Volume phantomVolume() {
  io::PhantomSource source(phantomOptions());
  return sparse::ingest(source);
}

// The same phantom as a MetaImage (header and raw file) in `dir`: a scan the reader streams.
std::string phantomMhd(const test::TempDir& dir) {
  const std::string mhd = dir.file("p.mhd");
  io::writePhantom(mhd, phantomOptions());
  return mhd;
}

struct Results {
  sparse::LeafStats stats;
  sparse::Histograms histograms;
  sparse::FeatureSize features;
  std::vector<sparse::Pore> pores;
  std::string poresCsv;
};

Results run(sparse::ScanChunks& chunks, const sparse::ChunkPlan& plan, const std::string& csvPath) {
  Results r;
  r.stats = sparse::computeLeafStats(chunks, plan);
  r.histograms = sparse::computeHistograms(chunks, plan, r.stats.gradientMax);
  const sparse::PoreSettings s = sparse::derivePoreSettings(r.histograms, chunks.header().scan().voxelCount());
  r.features = sparse::computeFeatureSize(chunks, plan, r.stats, s.features);
  r.pores = sparse::findPores(chunks, plan, r.features, s.pores);
  sparse::writePoresCsv(chunks.header(), r.pores, csvPath);
  r.poresCsv = test::readText(csvPath);
  return r;
}

void expectSame(const Results& whole, const Results& chunked) {
  EXPECT_TRUE(whole.stats == chunked.stats);
  EXPECT_TRUE(whole.histograms == chunked.histograms);
  EXPECT_EQ(sparse::histogram2dCsv(whole.histograms.densityGradient),
            sparse::histogram2dCsv(chunked.histograms.densityGradient));
  ASSERT_EQ(whole.features.regions().size(), chunked.features.regions().size());
  for (std::size_t i = 0; i < whole.features.regions().size(); ++i) {
    EXPECT_EQ(whole.features.regions()[i].size, chunked.features.regions()[i].size) << "region " << i;
    EXPECT_EQ(whole.features.regions()[i].touchesBorder, chunked.features.regions()[i].touchesBorder);
  }
  EXPECT_EQ(whole.features.nodeRegion_, chunked.features.nodeRegion_);
  EXPECT_TRUE(whole.features.histogram() == chunked.features.histogram());
  EXPECT_EQ(whole.pores.size(), chunked.pores.size());
  EXPECT_EQ(whole.poresCsv, chunked.poresCsv);
}

}  // namespace

TEST(Chunked, VdbFileChunksEqualOneWholePass) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(volume, vdb, false);

  auto memory = sparse::memoryChunks(volume);
  const Results whole = run(*memory, sparse::wholeScanPlan(volume.info()), dir.file("whole.csv"));
  ASSERT_GT(whole.pores.size(), 5u);  // the comparison covers real pores

  auto file = sparse::vdbFileChunks(vdb);
  EXPECT_FALSE(file->inMemory());
  EXPECT_EQ(file->header().scan().dims, volume.scan().dims);
  EXPECT_EQ(file->header().info().contentHash, volume.info().contentHash);
  // A window holds only its slices (whole leaves): out of core, not the whole tree.
  const sparse::Volume window = file->window(16, 24);
  EXPECT_GT(window.leafCount(), 0);
  EXPECT_LT(window.leafCount() * 4, volume.leafCount());
  for (std::int64_t layers : {1, 3, 5}) {
    SCOPED_TRACE(layers);
    const sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), layers);
    EXPECT_EQ(plan.chunks.size(), static_cast<std::size_t>((13 + layers - 1) / layers));
    expectSame(whole, run(*file, plan, dir.file("chunked.csv")));
  }
}

TEST(Chunked, MemoryChunksEqualOneWholePass) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  auto memory = sparse::memoryChunks(volume);
  const Results whole = run(*memory, sparse::wholeScanPlan(volume.info()), dir.file("whole.csv"));
  expectSame(whole, run(*memory, sparse::fixedChunkPlan(volume.info(), 2), dir.file("chunked.csv")));
  // The Volume overloads are the one-chunk case.
  EXPECT_TRUE(sparse::computeLeafStats(volume) == whole.stats);
}

TEST(Chunked, AnalyzeScanFromVdbChunksMatchesAndIsCached) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(volume, vdb, false);
  const sparse::ScanAnalysis whole = sparse::analyzeScan(volume, sparse::ScanCache(false));
  auto file = sparse::vdbFileChunks(vdb);
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), 2);
  const sparse::ScanAnalysis first = sparse::analyzeScan(*file, plan, sparse::ScanCache(true));
  EXPECT_FALSE(first.fromCache);
  EXPECT_TRUE(first.stats == whole.stats);
  EXPECT_TRUE(first.histograms == whole.histograms);
  EXPECT_EQ(first.cachePath, vdb + ".ctvdb-cache");
  const sparse::ScanAnalysis second = sparse::analyzeScan(*file, plan, sparse::ScanCache(true));
  EXPECT_TRUE(second.fromCache);
  EXPECT_TRUE(second.histograms == whole.histograms);
}

TEST(Chunked, PlanKeepsWindowsWithinTheBudget) {
  sparse::VolumeInfo info;
  info.scan.dims = {2048, 2048, 1000};
  info.scan.type = io::VoxelType::UInt16;
  info.storage = sparse::StorageType::UInt16;
  const std::int64_t perLayer = 256 * 256;
  const std::int64_t fixed = 125 * perLayer * sparse::scanBytesPerBlock();
  for (std::int64_t mb : {3600, 5000, 8000}) {
    const std::int64_t budget = mb << 20;
    const sparse::ChunkPlan plan = sparse::planChunks(info, budget, 1);
    SCOPED_TRACE(mb);
    EXPECT_TRUE(plan.fits);
    EXPECT_GT(plan.chunks.size(), 1u);
    EXPECT_LE(fixed + plan.windowBytes, budget);
    // Thicker chunks would not fit.
    EXPECT_GT(fixed + (plan.blockLayers + 3) * perLayer * sparse::windowBytesPerBlock(info), budget);
    // The chunks cover every layer once, in order.
    std::int64_t next = 0;
    for (const auto& c : plan.chunks) {
      EXPECT_EQ(c[0], next);
      EXPECT_GT(c[1], c[0]);
      next = c[1];
    }
    EXPECT_EQ(next, 125);
  }
  EXPECT_TRUE(sparse::planChunks(info, std::int64_t{64} << 30, 1).whole());
  const sparse::ChunkPlan tiny = sparse::planChunks(info, std::int64_t{1400} << 20, 1);
  EXPECT_FALSE(tiny.fits);
  EXPECT_EQ(tiny.blockLayers, 1);
}

TEST(Chunked, OpenScanWithinGoesOutOfCoreOnlyForBigVdbFiles) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(volume, vdb, false);
  const sparse::OpenedScan big = sparse::openScanWithin(vdb, {}, std::int64_t{64} << 30);
  EXPECT_TRUE(big.chunks->inMemory());
  EXPECT_TRUE(big.plan.whole());
  EXPECT_TRUE(big.note.empty());
  const std::int64_t small = 3 * 12 * 11 * sparse::windowBytesPerBlock(volume.info()) +
                             13 * 12 * 11 * sparse::scanBytesPerBlock() + 6 * 12 * 11 * 1024;
  const sparse::OpenedScan tight = sparse::openScanWithin(vdb, {}, small);
  EXPECT_FALSE(tight.chunks->inMemory());
  EXPECT_EQ(tight.plan.blockLayers, 1);
  EXPECT_NE(tight.note.find("out of core"), std::string::npos);
}

TEST(Chunked, LhOverVdbChunksEqualsOneWholePass) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(volume, vdb, false);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(volume, sparse::ScanCache(false));
  sparse::LhOptions o;
  o.maxSteps = 12;  // reach 6 + 2 voxels: one layer of halo
  EXPECT_EQ(sparse::lhHaloLayers(o), 1);
  EXPECT_EQ(sparse::lhHaloLayers(sparse::LhOptions{}), 2);
  const sparse::LhVolume whole = sparse::computeLh(volume, o, nullptr, &analysis.histograms);
  ASSERT_GT(whole.tracedVoxels(), 1000);

  auto file = sparse::vdbFileChunks(vdb);
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(file->header().info(), 2);
  std::int64_t checked = 0, mismatches = 0, lastZ = 0;
  const auto& dims = volume.scan().dims;
  const sparse::LhVolume chunked =
      sparse::computeLh(*file, plan, o, analysis.histograms, nullptr,
                        [&](const sparse::LhVolume& part, std::int64_t z0, std::int64_t z1) {
                          EXPECT_EQ(z0, lastZ);
                          lastZ = z1;
                          for (std::int64_t z = z0; z < z1; ++z)
                            for (std::int64_t y = 0; y < dims[1]; y += 3)
                              for (std::int64_t x = 0; x < dims[0]; ++x) {
                                ++checked;
                                if (part.first(x, y, z) != whole.first(x, y, z) ||
                                    part.second(x, y, z) != whole.second(x, y, z))
                                  ++mismatches;
                              }
                        });
  EXPECT_EQ(lastZ, dims[2]);
  EXPECT_GT(checked, 200000);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(chunked.histogram(), whole.histogram());
  EXPECT_EQ(chunked.tracedVoxels(), whole.tracedVoxels());
  EXPECT_EQ(chunked.limitedTraces(), whole.limitedTraces());
  EXPECT_EQ(chunked.threshold(), whole.threshold());
}

TEST(Chunked, SourceChunksStreamedFromTheReaderEqualOneWholePass) {
  test::TempDir dir;
  const std::string mhd = phantomMhd(dir);
  const sparse::Volume volume = sparse::loadScan(mhd);
  auto memory = sparse::memoryChunks(volume);
  const Results whole = run(*memory, sparse::wholeScanPlan(volume.info()), dir.file("whole.csv"));

  auto source = sparse::sourceChunks(mhd);
  EXPECT_FALSE(source->inMemory());
  EXPECT_FALSE(source->complete());  // range and hash come with the first pass
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(source->header().info(), 3);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(*source, plan, sparse::ScanCache(false));
  EXPECT_TRUE(source->complete());
  EXPECT_EQ(source->header().info().contentHash, volume.info().contentHash);
  EXPECT_EQ(source->header().info().minValue, volume.info().minValue);
  EXPECT_EQ(source->header().info().maxValue, volume.info().maxValue);
  EXPECT_TRUE(analysis.stats == whole.stats);
  EXPECT_TRUE(analysis.histograms == whole.histograms);
  expectSame(whole, run(*source, plan, dir.file("chunked.csv")));
  // A window holds only its slices.
  EXPECT_LT(source->window(40, 48).leafCount() * 4, volume.leafCount());
}

namespace {

// A float32 raw scan (dims in the name) of a smooth field with a few NaN, +Inf and -Inf voxels
// (none when `clean`), spread over several block layers.
std::string writeFloatScan(const test::TempDir& dir, bool clean) {
  const int nx = 40, ny = 36, nz = 50;
  std::vector<float> v(static_cast<std::size_t>(nx) * ny * nz);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        v[(static_cast<std::size_t>(z) * ny + y) * nx + x] =
            std::sin(0.21f * x) * std::cos(0.13f * y) * 900.0f + 17.5f * z - 300.0f;
  if (!clean) {
    const float inf = std::numeric_limits<float>::infinity();
    v[(static_cast<std::size_t>(9) * ny + 5) * nx + 3] = std::numeric_limits<float>::quiet_NaN();
    v[(static_cast<std::size_t>(23) * ny + 30) * nx + 39] = inf;
    v[(static_cast<std::size_t>(41) * ny + 0) * nx + 20] = -inf;
    v[(static_cast<std::size_t>(49) * ny + 35) * nx + 0] = inf;
  }
  const std::string path = dir.file(clean ? "clean_40x36x50_float32.raw" : "f_40x36x50_float32.raw");
  test::writeBytes(path, v.data(), v.size() * sizeof(float));
  return path;
}

// Every voxel of the window's own slices [z0, z1) equals the whole scan's.
std::int64_t voxelMismatches(const sparse::Volume& window, const sparse::Volume& whole, std::int64_t z0, std::int64_t z1) {
  const auto& d = whole.scan().dims;
  std::int64_t bad = 0;
  for (std::int64_t z = z0; z < z1; ++z)
    for (std::int64_t y = 0; y < d[1]; ++y)
      for (std::int64_t x = 0; x < d[0]; ++x)
        if (window.value(x, y, z) != whole.value(x, y, z)) ++bad;
  return bad;
}

}  // namespace

TEST(Chunked, SourceChunksQuantizeAndClampFloatScansOutOfCoreEqualOneWholePass) {
  test::TempDir dir;
  using NF = sparse::IngestOptions::NonFinite;
  const std::string dirty = writeFloatScan(dir, false), clean = writeFloatScan(dir, true);
  struct Case {
    std::string path;
    bool quantize;
    NF nonFinite;
  };
  for (const Case& c : {Case{dirty, true, NF::Clamp}, Case{dirty, true, NF::Zero}, Case{dirty, false, NF::Clamp},
                        Case{clean, true, NF::Refuse}}) {
    SCOPED_TRACE(c.path + (c.quantize ? " quantize" : "") + " nonfinite " + std::to_string(static_cast<int>(c.nonFinite)));
    sparse::LoadOptions options;
    options.ingest.quantize = c.quantize;
    options.ingest.nonFinite = c.nonFinite;
    const sparse::Volume whole = sparse::loadScan(c.path, options);
    const sparse::ScanAnalysis wholeAnalysis = sparse::analyzeScan(whole, sparse::ScanCache(false));

    auto source = sparse::sourceChunks(c.path, options);
    const sparse::ChunkPlan plan = sparse::fixedChunkPlan(source->header().info(), 1);
    ASSERT_EQ(plan.chunks.size(), 7u);
    const sparse::ScanAnalysis analysis = sparse::analyzeScan(*source, plan, sparse::ScanCache(false));
    const sparse::VolumeInfo& h = source->header().info();
    EXPECT_TRUE(source->complete());
    EXPECT_EQ(h.storage, whole.info().storage);
    EXPECT_EQ(h.offset, whole.info().offset);
    EXPECT_EQ(h.scale, whole.info().scale);
    EXPECT_EQ(h.quantizationError, whole.info().quantizationError);
    EXPECT_EQ(h.minValue, whole.info().minValue);
    EXPECT_EQ(h.maxValue, whole.info().maxValue);
    EXPECT_EQ(h.contentHash, whole.info().contentHash);
    EXPECT_TRUE(analysis.stats == wholeAnalysis.stats);
    EXPECT_TRUE(analysis.histograms == wholeAnalysis.histograms);
    for (const auto& chunk : plan.chunks) {
      const auto w = sparse::chunkWindow(h, chunk, 1);
      const std::int64_t z0 = chunk[0] * 8, z1 = std::min<std::int64_t>(chunk[1] * 8, 50);
      EXPECT_EQ(voxelMismatches(source->window(w[0], w[1]), whole, z0, z1), 0) << "slices " << z0 << ".." << z1;
    }
  }
  // Refused: the first pass counts the whole scan's NaN and Inf, as the whole read does.
  sparse::LoadOptions refuse;
  refuse.ingest.quantize = true;
  std::string expected, got;
  try {
    sparse::loadScan(dirty, refuse);
  } catch (const io::InputError& e) {
    expected = e.what();
  }
  try {
    sparse::sourceChunks(dirty, refuse)->window(0, 8);
  } catch (const io::InputError& e) {
    got = e.what();
  }
  EXPECT_NE(expected.find("4 voxels are NaN or Inf; the first is at (3, 5, 9)"), std::string::npos) << expected;
  EXPECT_EQ(got, expected);
}

TEST(Chunked, VdbFileChunksWindowsAreLoadedAndRestartFromTheTop) {
  test::TempDir dir;
  const sparse::Volume volume = phantomVolume();
  const std::string vdb = dir.file("p.vdb");
  sparse::writeVolumeVdb(volume, vdb, false);
  auto file = sparse::vdbFileChunks(vdb);
  EXPECT_GT(file->openBytes(), 0);
  // Two passes in z order, then a window out of order: each holds its slices' voxels.
  for (int pass = 0; pass < 2; ++pass)
    for (std::int64_t z = 0; z < 100; z += 24) {
      const sparse::Volume w = file->window(std::max<std::int64_t>(0, z - 8), std::min<std::int64_t>(100, z + 32));
      EXPECT_EQ(voxelMismatches(w, volume, z, std::min<std::int64_t>(100, z + 24)), 0) << "pass " << pass << " z " << z;
    }
  EXPECT_EQ(voxelMismatches(file->window(40, 56), volume, 40, 56), 0);
  // The planner counts what the open file keeps.
  const sparse::VolumeInfo& info = file->header().info();
  const std::int64_t budget = 13 * 12 * 11 * (sparse::scanBytesPerBlock() + 2 * sparse::windowBytesPerBlock(info));
  EXPECT_GT(sparse::planChunks(info, budget, 1, file->openBytes()).chunks.size(),
            sparse::planChunks(info, budget, 1, 0).chunks.size());
}

// A job done with the voxels lets go of the tree: the header keeps the scan's info, transform and
// grid type with no leaves, and a Volume held elsewhere keeps its voxels.
TEST(Chunked, MemoryChunksReleaseTheirVoxelsAndKeepTheHeader) {
  const sparse::Volume volume = phantomVolume();
  const auto chunks = sparse::memoryChunks(volume);
  ASSERT_GT(chunks->header().leafCount(), 0);
  chunks->releaseVoxels();
  const sparse::Volume& header = chunks->header();
  EXPECT_EQ(header.leafCount(), 0);
  EXPECT_EQ(header.tileBlockCount(), 0);
  EXPECT_EQ(header.scan().dims, volume.scan().dims);
  EXPECT_EQ(header.info().storage, volume.info().storage);
  EXPECT_EQ(header.impl().grid->type(), volume.impl().grid->type());
  EXPECT_EQ(header.impl().grid->transform(), volume.impl().grid->transform());
  EXPECT_GT(volume.leafCount(), 0);  // the caller's Volume is untouched
}

// A block table of a band of block layers holds the same entries there as the whole scan's.
TEST(Chunked, BlockTableOfABandEqualsTheWholeTableThere) {
  const sparse::Volume volume = phantomVolume();
  sparse::visitGrid(volume, [&](const auto& grid) {
    using TreeT = typename std::decay_t<decltype(grid)>::TreeType;
    const auto& dims = volume.scan().dims;
    const sparse::BlockTable<TreeT> whole(grid.tree(), dims);
    for (const auto& band : {std::array<std::int64_t, 2>{0, 3}, {5, 9}, {11, 13}, {12, 40}}) {
      const sparse::BlockTable<TreeT> part(grid.tree(), dims, band[0], band[1]);
      EXPECT_EQ(part.size(), whole.size());
      const std::int64_t perLayer = whole.blocks()[0] * whole.blocks()[1];
      const std::int64_t last = std::min(band[1], whole.blocks()[2]);
      std::int64_t leaves = 0;
      for (std::int64_t b = band[0] * perLayer; b < last * perLayer; ++b) {
        ASSERT_EQ(part.at(b).leaf, whole.at(b).leaf) << b;
        ASSERT_EQ(part.at(b).value, whole.at(b).value) << b;
        leaves += part.at(b).leaf != nullptr;
      }
      EXPECT_GT(leaves, 0);
    }
  });
}

// A selected window (the boxes of candidates measured out of core) holds the selected blocks'
// voxels as a whole window does. Read from the scan's reader, once it has been read through, it
// builds only those; from a .vdb, it loads only those.
TEST(Chunked, SelectedWindowsHoldTheSelectedBlocksOnly) {
  test::TempDir dir;
  const std::string mhd = phantomMhd(dir);
  const sparse::Volume volume = sparse::loadScan(mhd);
  sparse::writeVolumeVdb(volume, dir.file("p.vdb"), false);
  sparse::BlockSelection only(12, 11, 3, 8);  // slices 24..63
  only.addBox({10, 20, 30}, {25, 33, 41});      // blocks x 1..3, y 2..4, z 3..5
  only.addBox({80, 0, 56}, {89, 7, 63});        // x 10..11, y 0, z 7
  EXPECT_EQ(only.count(), 3 * 3 * 3 + 2);
  sparse::BlockSelection byIndex(12, 11, 3, 8);
  byIndex.addBlock((5 * 11 + 4) * 12 + 3);  // block (3, 4, 5)
  byIndex.addBlock((5 * 11 + 4) * 12 + 3);  // again: counted once
  byIndex.addBlock((2 * 11 + 4) * 12 + 3);  // below the layers: left out
  EXPECT_EQ(byIndex.count(), 1);
  EXPECT_TRUE(byIndex.contains(3, 4, 5));
  EXPECT_TRUE(only.contains(3, 4, 5));
  EXPECT_FALSE(only.contains(3, 4, 6));
  EXPECT_FALSE(only.contains(1, 2, 2));  // below the selection's layers

  auto source = sparse::sourceChunks(mhd);
  // A raw file is read again for halos: the plan counts ingest's slabs in flight, no cache.
  EXPECT_EQ(source->openBytes(), sparse::kSlabSlots * 8 * 90 * 84 * 2);
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(source->header().info(), 4);
  sparse::forEachChunkWindow(*source, plan, 1, nullptr, [](const auto&, const sparse::Volume&, io::Interrupter*) {});
  ASSERT_TRUE(source->complete());
  auto file = sparse::vdbFileChunks(dir.file("p.vdb"));
  for (sparse::ScanChunks* chunks : {source.get(), file.get()}) {
    const sparse::Volume w = chunks->selectedWindow(24, 64, only);
    for (std::int64_t z = 24; z < 64; ++z)
      for (std::int64_t y = 0; y < 84; ++y)
        for (std::int64_t x = 0; x < 90; ++x)
          if (only.contains(x / 8, y / 8, z / 8)) {
            ASSERT_EQ(w.value(x, y, z), volume.value(x, y, z)) << x << " " << y << " " << z;
          }
  }
  // From the reader, no leaf beyond the selected blocks.
  EXPECT_LE(source->selectedWindow(24, 64, only).leafCount(), only.count());
  EXPECT_GT(source->window(24, 64).leafCount(), 4 * only.count());
}
