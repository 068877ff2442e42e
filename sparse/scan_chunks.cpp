#include "sparse/scan_chunks.h"

#include <openvdb/io/File.h>

#include <algorithm>

#include "io/input_error.h"
#include "sparse/vdb_metadata.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

std::int64_t layerCount(const VolumeInfo& info) { return (info.scan.dims[2] + 7) / 8; }
std::int64_t blocksPerLayer(const VolumeInfo& info) {
  return ((info.scan.dims[0] + 7) / 8) * ((info.scan.dims[1] + 7) / 8);
}

std::int64_t storedBytes(StorageType s) { return s == StorageType::UInt8 ? 1 : s == StorageType::UInt16 ? 2 : 4; }

class MemoryChunks : public ScanChunks {
 public:
  explicit MemoryChunks(Volume volume) : volume_(std::move(volume)) {}
  const Volume& header() const override { return volume_; }
  Volume window(std::int64_t, std::int64_t) override { return volume_; }
  bool inMemory() const override { return true; }

 private:
  Volume volume_;
};

class VdbFileChunks : public ScanChunks {
 public:
  explicit VdbFileChunks(const std::string& path) : path_(path) {
    initializeGrids();
    openvdb::io::File file(path);
    try {
      file.open(false);
    } catch (const std::exception& e) {
      throw io::InputError(path, std::string("not a readable OpenVDB file: ") + e.what());
    }
    if (!file.hasGrid("density")) throw io::InputError(path, "no grid named \"density\": not a ctvdb .vdb file");
    openvdb::GridBase::Ptr meta;
    try {
      meta = file.readGridMetadata("density");
    } catch (const std::exception& e) {
      throw io::InputError(path, std::string("cannot read the grid \"density\": ") + e.what());
    }
    auto impl = std::make_shared<Volume::Impl>();
    if (!readVolumeInfo(*meta, path, &impl->info))
      throw io::InputError(path, "the grid \"density\" has no ctvdb_dims: not written by ctvdb (read it whole)");
    impl->grid = meta;  // the right grid type, an empty tree, the transform
    header_ = Volume(impl);
  }
  const Volume& header() const override { return header_; }
  bool inMemory() const override { return false; }

  Volume window(std::int64_t z0, std::int64_t z1) override {
    const auto& dims = header_.scan().dims;
    z0 = std::clamp<std::int64_t>(z0, 0, dims[2]);
    z1 = std::clamp<std::int64_t>(z1, z0, dims[2]);
    // Whole leaves: the clip box is leaf-aligned in z and covers x and y, so every leaf is
    // either inside (delay-loaded) or outside (skipped), never clipped voxel by voxel.
    const std::int64_t lz0 = z0 / 8 * 8, lz1 = std::max<std::int64_t>(lz0 + 1, (z1 + 7) / 8 * 8);
    const auto& xf = header_.impl().grid->transform();
    // World coordinates of voxel centres, well inside the integer cells, for any rounding rule.
    const openvdb::Vec3d lo = xf.indexToWorld(openvdb::Vec3d(-8.0, -8.0, static_cast<double>(lz0)));
    const openvdb::Vec3d hi = xf.indexToWorld(
        openvdb::Vec3d(static_cast<double>(dims[0] + 8), static_cast<double>(dims[1] + 8), static_cast<double>(lz1 - 1)));
    const openvdb::BBoxd box(openvdb::Vec3d(std::min(lo[0], hi[0]), std::min(lo[1], hi[1]), std::min(lo[2], hi[2])),
                             openvdb::Vec3d(std::max(lo[0], hi[0]), std::max(lo[1], hi[1]), std::max(lo[2], hi[2])));
    openvdb::GridBase::Ptr grid;
    try {
      // Read through a plain stream, not a mapping: a clipped read walks the whole file (the
      // topology, then every leaf's buffer, skipped or read), and through a mapping every page
      // it passes would count in resident memory, the whole file by the last window. So each
      // window holds only its own leaves.
      openvdb::io::File file(path_);
      file.open(false);
      grid = file.readGrid("density", box);
      file.close();
    } catch (const std::exception& e) {
      throw io::InputError(path_, std::string("cannot read slices ") + std::to_string(z0) + ".." +
                                      std::to_string(z1 - 1) + ": " + e.what());
    }
    auto impl = std::make_shared<Volume::Impl>();
    impl->grid = grid;
    impl->info = header_.info();
    return Volume(impl);
  }

 private:
  std::string path_;
  Volume header_;
};

ChunkPlan planOf(const VolumeInfo& info, std::int64_t layers, std::int64_t haloLayers) {
  ChunkPlan plan;
  const std::int64_t n = layerCount(info);
  layers = std::clamp<std::int64_t>(layers, 1, std::max<std::int64_t>(n, 1));
  plan.blockLayers = layers;
  for (std::int64_t bz = 0; bz < n; bz += layers) plan.chunks.push_back({bz, std::min(n, bz + layers)});
  plan.windowBytes = (std::min(n, layers + 2 * haloLayers)) * blocksPerLayer(info) * windowBytesPerBlock(info);
  return plan;
}

}  // namespace

std::int64_t windowBytesPerBlock(const VolumeInfo& info) {
  // The leaf's voxels, the leaf node (mask, origin, buffer bookkeeping) and the window's
  // block table entry.
  return 512 * storedBytes(info.storage) + 96 + 16;
}

std::int64_t scanBytesPerBlock() {
  // Leaf statistics (12 + 8 while computed), the feature-size block regions while they are
  // built (~200 with their small allocations) and its tables, the pores' per-block lists, and
  // the whole file's topology that a clipped read of a .vdb walks before it clips (~110).
  return 384;
}

ChunkPlan planChunks(const VolumeInfo& info, std::int64_t budgetBytes, std::int64_t haloLayers) {
  const std::int64_t n = layerCount(info), perLayer = blocksPerLayer(info);
  // Plus the reader's slabs: ingest's two and the four a streamed source keeps for halos.
  const std::int64_t fixed = n * perLayer * scanBytesPerBlock() + 6 * perLayer * 512 * storedBytes(info.storage);
  const std::int64_t layerBytes = perLayer * windowBytesPerBlock(info);
  const std::int64_t room = budgetBytes - fixed;
  const std::int64_t windowLayers = layerBytes > 0 ? room / layerBytes : n;
  ChunkPlan plan = planOf(info, windowLayers - 2 * haloLayers, haloLayers);
  plan.fits = windowLayers - 2 * haloLayers >= 1;
  if (windowLayers >= n) plan = planOf(info, n, 0);  // the whole scan fits: one chunk
  return plan;
}

ChunkPlan wholeScanPlan(const VolumeInfo& info) { return planOf(info, layerCount(info), 0); }

ChunkPlan fixedChunkPlan(const VolumeInfo& info, std::int64_t layers) { return planOf(info, layers, 1); }

std::array<std::int64_t, 2> chunkWindow(const VolumeInfo& info, const std::array<std::int64_t, 2>& chunk,
                                        std::int64_t haloLayers) {
  const std::int64_t nz = info.scan.dims[2];
  return {std::max<std::int64_t>(0, (chunk[0] - haloLayers) * 8), std::min<std::int64_t>(nz, (chunk[1] + haloLayers) * 8)};
}

std::unique_ptr<ScanChunks> memoryChunks(const Volume& volume) { return std::make_unique<MemoryChunks>(volume); }

std::unique_ptr<ScanChunks> vdbFileChunks(const std::string& path) { return std::make_unique<VdbFileChunks>(path); }

}  // namespace ctvdb::sparse
