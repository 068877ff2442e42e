#include "sparse/scan_chunks.h"

#include <openvdb/io/File.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <thread>
#include <utility>

#include "io/input_error.h"
#include "sparse/freed_memory.h"
#include "sparse/mapped_pages.h"
#include "sparse/slab_pipeline.h"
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
  ~MemoryChunks() override {
    if (release_.joinable()) release_.join();
  }
  const Volume& header() const override { return volume_; }
  Volume window(std::int64_t, std::int64_t) override { return volume_; }
  bool inMemory() const override { return true; }
  // The tree is freed on a thread of its own, beside the exports that follow (its leaves one by
  // one: 2.7 s for the 8 GB scan's 8.4 M leaves, bench/RESULTS.md).
  void releaseVoxels() override {
    auto header = std::make_shared<Volume::Impl>();
    header->grid = volume_.impl().grid->copyGridWithNewTree();
    header->info = volume_.info();
    if (release_.joinable()) release_.join();
    release_ = std::thread([old = std::exchange(volume_, Volume(header))]() mutable { old = Volume(); });
  }

 private:
  Volume volume_;
  std::thread release_;
};

// The window's copy of the master tree's nodes in block layers [lz0, lz1) (slices, leaf-aligned):
// leaves (their buffers still out of core, so the master never loads them), 8^3 tiles and any
// coarser tiles that reach into the window. `layers` gets the copied leaves by block layer.
template <typename GridT>
typename GridT::Ptr copyLayers(const GridT& master, int lz0, int lz1,
                               std::vector<std::vector<typename GridT::TreeType::LeafNodeType*>>& layers) {
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;
  auto out = openvdb::gridPtrCast<GridT>(master.copyGridWithNewTree());
  auto acc = out->getAccessor();
  const auto overlaps = [&](const openvdb::Coord& origin, int dim) { return origin.z() < lz1 && origin.z() + dim > lz0; };
  const auto& root = master.tree().root();
  using N2 = typename TreeT::RootNodeType::ChildNodeType;
  using N1 = typename N2::ChildNodeType;
  for (auto t = root.cbeginValueOn(); t; ++t)
    if (overlaps(t.getCoord(), N2::DIM)) acc.addTile(3, t.getCoord(), *t, true);
  for (auto i2 = root.cbeginChildOn(); i2; ++i2) {
    if (!overlaps(i2->origin(), N2::DIM)) continue;
    for (auto t = i2->cbeginValueOn(); t; ++t)
      if (overlaps(t.getCoord(), N1::DIM)) acc.addTile(2, t.getCoord(), *t, true);
    for (auto i1 = i2->cbeginChildOn(); i1; ++i1) {
      if (!overlaps(i1->origin(), N1::DIM)) continue;
      for (auto t = i1->cbeginValueOn(); t; ++t)
        if (overlaps(t.getCoord(), LeafT::DIM)) acc.addTile(1, t.getCoord(), *t, true);
      for (auto leaf = i1->cbeginChildOn(); leaf; ++leaf) {
        if (!overlaps(leaf->origin(), LeafT::DIM)) continue;
        auto* copy = new LeafT(*leaf);  // out of core: copies where its voxels are in the file
        acc.addLeaf(copy);
        layers[static_cast<std::size_t>((leaf->origin().z() - lz0) / 8)].push_back(copy);
      }
    }
  }
  return out;
}

// Below this many bytes of leaves loaded, the mapped pages are not released yet.
constexpr std::int64_t kReleaseEveryBytes = std::int64_t{32} << 20;
// The master tree's memory per leaf, its voxels out of core (measured: see openBytes).
constexpr std::int64_t kTopologyBytesPerBlock = 192;

std::int64_t blocksOf(const VolumeInfo& info) { return layerCount(info) * blocksPerLayer(info); }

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
  std::int64_t openBytes() const override {
    // Per block at most (every block a leaf): the out-of-core leaf node (96 bytes and its
    // allocation), its file position record (64) and its slot in the internal nodes (8); plus
    // the pages between releases (one batch of leaves, or ~20 ms of the topology read).
    const std::int64_t blocks = blocksOf(header_.info());
    return blocks * kTopologyBytesPerBlock + std::min(2 * kReleaseEveryBytes, blocks * windowBytesPerBlock(header_.info()));
  }

  Volume window(std::int64_t z0, std::int64_t z1) override { return load(z0, z1, nullptr); }
  Volume selectedWindow(std::int64_t z0, std::int64_t z1, const BlockSelection& only) override {
    return load(z0, z1, &only);
  }

 private:
  // The window's leaves, all of them or the `only` ones, loaded from the file (the others stay
  // out of core in the copy: read if touched).
  Volume load(std::int64_t z0, std::int64_t z1, const BlockSelection* only) {
    returnFreedMemoryNearBudget();
    const auto& dims = header_.scan().dims;
    z0 = std::clamp<std::int64_t>(z0, 0, dims[2]);
    z1 = std::clamp<std::int64_t>(z1, z0, dims[2]);
    const int lz0 = static_cast<int>(z0 / 8 * 8), lz1 = static_cast<int>(std::max<std::int64_t>(lz0 + 8, (z1 + 7) / 8 * 8));
    try {
      if (!master_.impl().grid) readTopology();
      auto impl = std::make_shared<Volume::Impl>();
      impl->info = header_.info();
      impl->grid = visitGrid(master_, [&](const auto& grid) -> openvdb::GridBase::Ptr {
        using GridT = std::decay_t<decltype(grid)>;
        using LeafT = typename GridT::TreeType::LeafNodeType;
        std::vector<std::vector<LeafT*>> layers(static_cast<std::size_t>((lz1 - lz0) / 8));
        auto out = copyLayers(grid, lz0, lz1, layers);
        // Load the window's leaves now, in parallel, a few layers at a time, and give back the
        // file's pages that each batch touched: resident memory holds the window, not the file.
        std::int64_t pending = 0;
        for (const auto& layer : layers) {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, layer.size(), 64), [&](const auto& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
              const openvdb::Coord o = layer[i]->origin();
              if (!only || only->contains(o.x() >> 3, o.y() >> 3, o.z() >> 3)) layer[i]->buffer().data();
            }
          });
          pending += static_cast<std::int64_t>(layer.size() * sizeof(typename LeafT::ValueType) * LeafT::SIZE);
          if (pending >= kReleaseEveryBytes) {
            releaseMappedPages(path_);
            pending = 0;
          }
        }
        if (pending > 0) releaseMappedPages(path_);
        return out;
      });
      return Volume(impl);
    } catch (const io::InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw io::InputError(path_, std::string("cannot read slices ") + std::to_string(z0) + ".." +
                                      std::to_string(z1 - 1) + ": " + e.what());
    }
  }

  // The grid with delayed loading: its topology in memory, every leaf's voxels left in the file
  // (a leaf is loaded when touched). OpenVDB reads the file through a mapping and passes every
  // page on the way (each leaf's header before its buffer), so a thread gives the pages back
  // while it reads, and after, every 20 ms; otherwise the whole file would count as resident.
  void readTopology() {
    openvdb::io::File file(path_);
    file.setCopyMaxBytes(0);  // map the file itself, never a private copy in the temp folder
    file.open(true);
    // Kept while the file is open: whatever touches the mapping (the topology read, loads)
    // gives the pages back within an interval.
    releaser_ = std::make_unique<MappedPageReleaser>(path_, 20);
    openvdb::GridBase::Ptr grid = file.readGrid("density");
    file.close();
    releaseMappedPages(path_);
    auto impl = std::make_shared<Volume::Impl>();
    impl->grid = grid;
    impl->info = header_.info();
    master_ = Volume(impl);
  }

  std::string path_;
  Volume header_;
  Volume master_;  // empty until the first window
  std::unique_ptr<MappedPageReleaser> releaser_;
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
  return kLeafVoxels * storedBytes(info.storage) + 96 + 16;
}

std::int64_t scanBytesPerBlock() {
  // Leaf statistics (12 + 8 while computed), the feature-size labels and their block regions
  // while they are built (24 bytes a region, sparse/block_labels.h), the pores' seeds. Measured
  // ~100 at the peak of the pore job on the 1 GB phantom (bench/RESULTS.md); noisier scans hold
  // more regions a block.
  return 160;
}

ChunkPlan planChunks(const VolumeInfo& info, std::int64_t budgetBytes, std::int64_t haloLayers,
                     std::int64_t openBytes) {
  const std::int64_t n = layerCount(info), perLayer = blocksPerLayer(info);
  // Plus what the source keeps open (a reader's slabs, a .vdb's topology).
  const std::int64_t fixed = n * perLayer * scanBytesPerBlock() + openBytes;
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
