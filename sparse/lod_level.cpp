#include "sparse/lod_level.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sparse/block_table.h"
#include "sparse/ingest.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

io::VoxelType voxelType(StorageType s) {
  switch (s) {
    case StorageType::UInt8: return io::VoxelType::UInt8;
    case StorageType::UInt16: return io::VoxelType::UInt16;
    case StorageType::Float: return io::VoxelType::Float32;
  }
  return io::VoxelType::UInt16;
}

// The fine voxels a coarse slab needs: a Volume that holds at least fine slices [z0, z1) of the
// finer level (the whole finer level, or a window of a scan worked on in chunks), and the slices
// [z0, end) it holds, end >= z1.
struct FineWindow {
  Volume volume;
  std::int64_t end = 0;
};
using FineWindowFn = std::function<FineWindow(std::int64_t z0, std::int64_t z1)>;

// The coarse level as a stream of slices, computed from the finer level's block table. ingest
// reads the slices in z order, one call at a time, so a window serves the slabs it covers.
template <typename TreeT>
class DownsampleSource final : public io::SliceSource {
 public:
  using ValueT = typename TreeT::ValueType;
  DownsampleSource(const Volume& finer, FineWindowFn fetch)
      : fetch_(std::move(fetch)), fine_(finer.scan().dims), storage_(finer.info().storage), name_(finer.info().sourcePath + " (level)") {
    const io::ScanInfo& s = finer.scan();
    info_ = s;
    info_.type = voxelType(finer.info().storage);
    info_.dims = lodDims(s.dims, 1);
    for (int a = 0; a < 3; ++a) {
      info_.spacing[a] = 2 * s.spacing[a];
      info_.origin[a] = s.origin[a] + 0.5 * s.spacing[a];
    }
  }
  const io::ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return name_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    const std::int64_t f0 = 2 * z0, f1 = std::min(2 * (z0 + count), fine_[2]);
    if (!table_ || f0 < have_[0] || f1 > have_[1]) {
      table_.reset();
      window_ = Volume();  // at most one window in memory
      FineWindow w = fetch_(f0, f1);
      window_ = std::move(w.volume);
      have_ = {f0, std::max(f1, w.end)};
      if (window_.scan().dims != fine_ || window_.info().storage != storage_)
        throw std::logic_error("a window of the finer level does not match it");
      table_ = std::make_unique<BlockTable<TreeT>>(static_cast<const openvdb::Grid<TreeT>&>(*window_.impl().grid).tree(), fine_);
    }
    auto* out = static_cast<ValueT*>(dst);
    const auto& d = info_.dims;
    const BlockTable<TreeT>& table = *table_;
    // The 2 x 2 x 2 fine voxels of a coarse voxel start at even coordinates, so they lie in one fine
    // block: one table entry serves them all (and 4 coarse voxels in x). A constant block gives its
    // value; the voxels counted are 1, 2, 4 or 8, so the integer path rounds exactly as
    // floor(mean + 0.5) does, and the float path sums in the same order as the definition.
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, count * d[1]), [&](const auto& r) {
      for (std::int64_t row = r.begin(); row != r.end(); ++row) {
        const std::int64_t z = z0 + row / d[1], y = row % d[1];
        const std::int64_t fz = 2 * z, fy = 2 * y;
        const int nz = fz + 1 < fine_[2] ? 2 : 1, ny = fy + 1 < fine_[1] ? 2 : 1;
        const int lz = inBlock(fz), ly = inBlock(fy);
        ValueT* dstRow = out + static_cast<std::size_t>(row) * d[0];
        constexpr std::int64_t kPerBlock = kLeafDim / 2;  // coarse voxels a fine block covers along x
        for (std::int64_t bx = 0; bx * kPerBlock < d[0]; ++bx) {
          const auto& e = table.at(bx, blockOf(fy), blockOf(fz));
          const std::int64_t x1 = std::min<std::int64_t>(d[0], bx * kPerBlock + kPerBlock);
          if (!e.leaf) {
            for (std::int64_t x = bx * kPerBlock; x < x1; ++x) dstRow[x] = e.value;
            continue;
          }
          const ValueT* v = e.leaf->buffer().data();
          for (std::int64_t x = bx * kPerBlock; x < x1; ++x) {
            const std::int64_t fx = 2 * x;
            const int nx = fx + 1 < fine_[0] ? 2 : 1, lx = inBlock(fx);
            const int n = nx * ny * nz;
            if constexpr (std::is_floating_point_v<ValueT>) {
              double sum = 0;
              for (int k = 0; k < nz; ++k)
                for (int j = 0; j < ny; ++j)
                  for (int i = 0; i < nx; ++i) sum += static_cast<double>(v[leafOffset(lx + i, ly + j, lz + k)]);
              dstRow[x] = static_cast<ValueT>(sum / n);
            } else {
              std::uint32_t sum = 0;
              for (int k = 0; k < nz; ++k)
                for (int j = 0; j < ny; ++j)
                  for (int i = 0; i < nx; ++i) sum += v[leafOffset(lx + i, ly + j, lz + k)];
              dstRow[x] = static_cast<ValueT>((sum + std::uint32_t(n / 2)) / std::uint32_t(n));
            }
          }
        }
      }
    });
  }

 private:
  FineWindowFn fetch_;
  std::array<std::int64_t, 3> fine_;
  StorageType storage_;
  Volume window_;
  std::unique_ptr<BlockTable<TreeT>> table_;
  std::array<std::int64_t, 2> have_{0, 0};
  io::ScanInfo info_;
  std::string name_;
};

}  // namespace

std::array<std::int64_t, 3> lodDims(const std::array<std::int64_t, 3>& dims, int level) {
  std::array<std::int64_t, 3> d = dims;
  for (int l = 0; l < level; ++l)
    for (auto& v : d) v = (v + 1) / 2;
  return d;
}

std::vector<LodLevelInfo> lodLevels(const std::array<std::int64_t, 3>& dims, int brickVoxels) {
  std::vector<LodLevelInfo> out;
  for (int l = 0;; ++l) {
    LodLevelInfo i;
    i.level = l;
    i.dims = lodDims(dims, l);
    std::int64_t b[3];
    for (int a = 0; a < 3; ++a) b[a] = (i.dims[a] + brickVoxels - 1) / brickVoxels;
    i.bricks = b[0] * b[1] * b[2];
    out.push_back(i);
    if (i.bricks == 1) return out;
  }
}

int coarserLevelCount(const std::array<std::int64_t, 3>& dims, int brickVoxels) {
  return static_cast<int>(lodLevels(dims, brickVoxels).size()) - 1;
}

Volume buildLodLevel(const Volume& finer, io::Interrupter* progress) {
  return visitGrid(finer, [&](const auto& grid) {
    using TreeT = typename std::decay_t<decltype(grid)>::TreeType;
    DownsampleSource<TreeT> source(finer, [&](std::int64_t, std::int64_t) { return FineWindow{finer, finer.scan().dims[2]}; });
    return ingest(source, IngestOptions{}, progress);
  });
}

Volume buildLodLevel(ScanChunks& chunks, const ChunkPlan& plan, io::Interrupter* progress) {
  const Volume& header = chunks.header();
  if (chunks.inMemory()) return buildLodLevel(chunks.window(0, header.scan().dims[2]), progress);
  const std::int64_t depth = header.scan().dims[2], layers = (depth + 7) / 8;
  // A coarse slab (8 slices) needs fine layers [2s, 2s + 2): windows start on an even layer and
  // reach the end of the plan's chunk that holds it, one layer more where that end is odd.
  auto fetch = [&](std::int64_t z0, std::int64_t z1) {
    const std::int64_t l0 = z0 / 8;
    std::int64_t l1 = (z1 + 7) / 8;
    for (const auto& c : plan.chunks)
      if (c[0] <= l0 && l0 < c[1]) l1 = std::max(l1, c[1]);
    if (l1 % 2) ++l1;
    l1 = std::min(l1, layers);
    const std::int64_t end = std::min(8 * l1, depth);
    return FineWindow{chunks.window(z0, end), end};
  };
  return visitGrid(header, [&](const auto& grid) {
    using TreeT = typename std::decay_t<decltype(grid)>::TreeType;
    DownsampleSource<TreeT> source(header, fetch);
    return ingest(source, IngestOptions{}, progress);
  });
}

}  // namespace ctvdb::sparse
