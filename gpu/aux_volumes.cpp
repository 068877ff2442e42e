#include "gpu/aux_volumes.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <type_traits>

#include "sparse/block_table.h"
#include "sparse/lh_grid.h"

namespace ctvdb::gpu {

LhPairVolume denseLhPair(const sparse::LhVolume& lh) {
  const auto& impl = lh.impl();
  LhPairVolume out;
  out.dims = impl.dims;
  const auto& d = out.dims;
  out.values.assign(static_cast<std::size_t>(d[0] * d[1] * d[2]) * 2, 0.0f);
  const double offset = impl.offset, scale = impl.scale;
  sparse::visitLhGrids(lh, [&](const auto& firstGrid, const auto& secondGrid) {
    using TreeT = typename std::decay_t<decltype(firstGrid)>::TreeType;
    static_assert(TreeT::LeafNodeType::LOG2DIM == 3, "x >> 3, x & 7: the 8^3 leaves of gpu/leaf_size.h");
    const sparse::BlockTable<TreeT> a(firstGrid.tree(), d), b(secondGrid.tree(), d);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, d[2]), [&](const auto& r) {
      for (std::int64_t z = r.begin(); z != r.end(); ++z)
        for (std::int64_t y = 0; y < d[1]; ++y)
          for (std::int64_t x = 0; x < d[0]; ++x) {
            const std::size_t i = static_cast<std::size_t>((z * d[1] + y) * d[0] + x) * 2;
            const int lx = int(x & 7), ly = int(y & 7), lz = int(z & 7);
            const double f = static_cast<double>(sparse::BlockTable<TreeT>::voxel(a.at(x >> 3, y >> 3, z >> 3), lx, ly, lz));
            const double s = static_cast<double>(sparse::BlockTable<TreeT>::voxel(b.at(x >> 3, y >> 3, z >> 3), lx, ly, lz));
            out.values[i] = static_cast<float>((f - offset) * scale);
            out.values[i + 1] = static_cast<float>((s - offset) * scale);
          }
    });
    return 0;
  });
  return out;
}

namespace {

// Every voxel's bin from binOf(feature size tag), in parallel over z.
template <typename BinOf>
SizeBinVolume sizeBins(const sparse::FeatureSize& fs, BinOf binOf) {
  SizeBinVolume out;
  out.dims = fs.dims();
  const auto& d = out.dims;
  out.bins.assign(static_cast<std::size_t>(d[0] * d[1] * d[2]), 0);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, d[2]), [&](const auto& r) {
    for (std::int64_t z = r.begin(); z != r.end(); ++z)
      for (std::int64_t y = 0; y < d[1]; ++y)
        for (std::int64_t x = 0; x < d[0]; ++x)
          out.bins[static_cast<std::size_t>((z * d[1] + y) * d[0] + x)] = binOf(fs.featureSize(x, y, z));
  });
  return out;
}

}  // namespace

SizeBinVolume denseSizeBins(const sparse::FeatureSize& fs) {
  const auto minSize = fs.options().minSize, maxSize = fs.options().maxSize;
  return sizeBins(fs, [&](float tag) { return static_cast<std::uint8_t>(sparse::FeatureSize::sizeBin(tag, minSize, maxSize)); });
}

SizeBinVolume denseSizeBins(const sparse::FeatureSize& fs, const std::vector<sparse::Pore>& pores) {
  // Regions too big stay 255; then each pore's own voxels get the bin of its voxel count.
  SizeBinVolume out = sizeBins(fs, [](float tag) { return static_cast<std::uint8_t>(tag == sparse::kTooBig ? 255 : 0); });
  const auto minSize = fs.options().minSize, maxSize = fs.options().maxSize;
  const auto& d = out.dims;
  for (const auto& p : pores) {
    const auto bin = static_cast<std::uint8_t>(
        sparse::FeatureSize::sizeBin(static_cast<float>(std::max<std::int64_t>(p.voxels, minSize)), minSize, maxSize));
    for (const auto& v : p.voxelList) out.bins[static_cast<std::size_t>((v[2] * d[1] + v[1]) * d[0] + v[0])] = bin;
  }
  return out;
}

}  // namespace ctvdb::gpu
