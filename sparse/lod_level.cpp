#include "sparse/lod_level.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "sparse/block_table.h"
#include "sparse/ingest.h"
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

// The coarse level as a stream of slices, computed from the finer level's block table.
template <typename TreeT>
class DownsampleSource final : public io::SliceSource {
 public:
  using ValueT = typename TreeT::ValueType;
  DownsampleSource(const Volume& finer, const TreeT& tree)
      : table_(tree, finer.scan().dims), fine_(finer.scan().dims), name_(finer.info().sourcePath + " (level)") {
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
    auto* out = static_cast<ValueT*>(dst);
    const auto& d = info_.dims;
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, count * d[1]), [&](const auto& r) {
      for (std::int64_t row = r.begin(); row != r.end(); ++row) {
        const std::int64_t z = z0 + row / d[1], y = row % d[1];
        for (std::int64_t x = 0; x < d[0]; ++x) {
          double sum = 0;
          int n = 0;
          for (std::int64_t fz = 2 * z; fz < std::min(2 * z + 2, fine_[2]); ++fz)
            for (std::int64_t fy = 2 * y; fy < std::min(2 * y + 2, fine_[1]); ++fy)
              for (std::int64_t fx = 2 * x; fx < std::min(2 * x + 2, fine_[0]); ++fx) {
                sum += static_cast<double>(BlockTable<TreeT>::voxel(table_.at(fx >> 3, fy >> 3, fz >> 3), int(fx & 7),
                                                                    int(fy & 7), int(fz & 7)));
                ++n;
              }
          const double mean = sum / n;
          ValueT v;
          if constexpr (std::is_floating_point_v<ValueT>) v = static_cast<ValueT>(mean);
          else v = static_cast<ValueT>(std::floor(mean + 0.5));
          out[static_cast<std::size_t>(row) * d[0] + x] = v;
        }
      }
    });
  }

 private:
  BlockTable<TreeT> table_;
  std::array<std::int64_t, 3> fine_;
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

Volume buildLodLevel(const Volume& finer, io::Interrupter* progress) {
  return visitGrid(finer, [&](const auto& grid) {
    using TreeT = typename std::decay_t<decltype(grid)>::TreeType;
    DownsampleSource<TreeT> source(finer, grid.tree());
    return ingest(source, IngestOptions{}, progress);
  });
}

}  // namespace ctvdb::sparse
