// The definition of ingestTyped (sparse/ingest_typed.h): a scan read slab by slab (8 slices, one
// block layer), each slab's 8^3 blocks built in parallel into leaves, tiles or background and
// added to the tree in block order. Included only by the TUs that instantiate it
// (sparse/ingest_uint8.cpp, ingest_uint16.cpp, ingest_float.cpp).
#pragma once
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "io/input_error.h"
#include "sparse/block_transpose.h"
#include "sparse/ingest_typed.h"
#include "sparse/leaf_layout.h"
#include "sparse/slab_pipeline.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace ingest_detail {

static_assert(kLeafLog2 == 3, "a slab is one layer of 8^3 blocks");

// The outcome of one 8^3 block of a slab.
template <typename LeafT>
struct BlockResult {
  enum Kind { Background, Tile, Leaf } kind = Background;
  typename LeafT::ValueType tileValue{};
  std::unique_ptr<LeafT> leaf;
  double minValue = std::numeric_limits<double>::infinity();
  double maxValue = -std::numeric_limits<double>::infinity();
  std::int64_t nonFinite = 0;
  std::int64_t firstNonFinite = -1;  // linear index in the scan
  double maxError = 0.0;             // |value as read - value stored|, when quantizing
};

template <typename SrcT, typename GridT>
class SlabBuilder {
 public:
  using ValueT = typename GridT::ValueType;
  using LeafT = typename GridT::TreeType::LeafNodeType;

  // nonFinite: the values stored for NaN, +Inf and -Inf voxels (when they are not refused).
  SlabBuilder(const io::ScanInfo& scan, double offset, double scale, ValueT background, std::optional<double> airBelow,
              std::array<double, 3> nonFinite = {0.0, 0.0, 0.0})
      : scan_(scan), offset_(offset), scale_(scale), background_(background), airBelow_(airBelow), nonFinite_(nonFinite) {}

  // The stored value of a value as read (rounded and clamped to integer storage).
  ValueT toStored(double v) const {
    if constexpr (std::is_integral_v<ValueT>) {
      const double s = std::round(v / scale_ + offset_);
      return static_cast<ValueT>(std::clamp(s, 0.0, static_cast<double>(std::numeric_limits<ValueT>::max())));
    } else {
      return static_cast<ValueT>(v);
    }
  }

  // Builds block (bx, by) of the slab whose first slice is z0 and which holds nz slices.
  void build(const SrcT* slab, std::int64_t z0, std::int64_t nz, std::int64_t bx, std::int64_t by,
             BlockResult<LeafT>& out) const {
    const std::int64_t nx = scan_.dims[0], ny = scan_.dims[1];
    const std::int64_t x0 = bx * kLeafDim, y0 = by * kLeafDim;
    const int wx = static_cast<int>(std::min<std::int64_t>(kLeafDim, nx - x0));
    const int wy = static_cast<int>(std::min<std::int64_t>(kLeafDim, ny - y0));
    const int wz = static_cast<int>(nz);
    const bool full = wx == kLeafDim && wy == kLeafDim && wz == kLeafDim;
    if constexpr (kTransposable) {
      if (full && !airBelow_) return buildFull(slab, z0, x0, y0, out);
    }

    ValueT values[kLeafVoxels];
    if (!full) std::fill(values, values + kLeafVoxels, background_);
    bool constant = true;
    ValueT first{};
    if constexpr (std::is_integral_v<SrcT>) {
      if (!airBelow_) {
        convertIntegerBlock(slab, x0, y0, wx, wy, wz, values, out, &constant, &first);
      } else {
        convertGeneralBlock(slab, z0, x0, y0, wx, wy, wz, values, out, &constant, &first);
      }
    } else {
      convertGeneralBlock(slab, z0, x0, y0, wx, wy, wz, values, out, &constant, &first);
    }
    if (constant && first == background_) {
      out.kind = BlockResult<LeafT>::Background;
      return;
    }
    if (constant && full) {
      out.kind = BlockResult<LeafT>::Tile;
      out.tileValue = first;
      return;
    }
    out.kind = BlockResult<LeafT>::Leaf;
    auto leaf = std::make_unique<LeafT>(openvdb::Coord(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(z0)),
                                        background_, false);
    std::memcpy(leaf->buffer().data(), values, sizeof(values));
    if (full) {
      leaf->setValuesOn();
    } else {
      for (int x = 0; x < wx; ++x)
        for (int y = 0; y < wy; ++y)
          for (int z = 0; z < wz; ++z) leaf->setValueOn(static_cast<openvdb::Index>(leafOffset(x, y, z)));
    }
    out.leaf = std::move(leaf);
  }

 private:
  // Integer voxels stored with the same bits (int16: the top bit flipped, +32768).
  static constexpr bool kTransposable = std::is_integral_v<SrcT> && sizeof(SrcT) == sizeof(ValueT);

  // A full block of such voxels without --air: transposed 8x8 rows at a time (sparse/block_transpose.h).
  void buildFull(const SrcT* slab, std::int64_t z0, std::int64_t x0, std::int64_t y0, BlockResult<LeafT>& out) const {
    ValueT values[kLeafVoxels];
    ValueT lo{}, hi{};
    transposeBlock(slab, scan_.dims[0], scan_.dims[1], x0, y0, values, &lo, &hi);
    out.minValue = static_cast<double>(lo) - offset_;
    out.maxValue = static_cast<double>(hi) - offset_;
    if (lo == hi) {
      out.kind = lo == background_ ? BlockResult<LeafT>::Background : BlockResult<LeafT>::Tile;
      out.tileValue = lo;
      return;
    }
    // No fill with the background: every value is written next.
    auto leaf = std::make_unique<LeafT>(openvdb::PartialCreate(),
                                        openvdb::Coord(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(z0)),
                                        background_, false);
    leaf->buffer().allocate();
    std::memcpy(leaf->buffer().data(), values, sizeof(values));
    leaf->setValuesOn();
    out.kind = BlockResult<LeafT>::Leaf;
    out.leaf = std::move(leaf);
  }

  // The fast path for integer scans without --air: integer arithmetic only.
  void convertIntegerBlock(const SrcT* slab, std::int64_t x0, std::int64_t y0, int wx, int wy, int wz, ValueT* values,
                           BlockResult<LeafT>& out, bool* constant, ValueT* first) const {
    const std::int64_t nx = scan_.dims[0], ny = scan_.dims[1];
    const int offset = static_cast<int>(offset_);
    SrcT lo = std::numeric_limits<SrcT>::max(), hi = std::numeric_limits<SrcT>::lowest();
    const ValueT f = static_cast<ValueT>(slab[y0 * nx + x0] + offset);
    unsigned diff = 0;
    for (int z = 0; z < wz; ++z)
      for (int y = 0; y < wy; ++y) {
        const SrcT* row = slab + (static_cast<std::int64_t>(z) * ny + (y0 + y)) * nx + x0;
        ValueT* dst = values + leafOffset(0, y, z);
        for (int x = 0; x < wx; ++x) {
          const SrcT v = row[x];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          const ValueT stored = static_cast<ValueT>(v + offset);
          diff |= static_cast<unsigned>(stored ^ f);
          dst[leafOffset(x, 0, 0)] = stored;
        }
      }
    out.minValue = lo;
    out.maxValue = hi;
    *constant = diff == 0;
    *first = f;
  }

  // Any type, with --air and NaN checks.
  void convertGeneralBlock(const SrcT* slab, std::int64_t z0, std::int64_t x0, std::int64_t y0, int wx, int wy, int wz,
                           ValueT* values, BlockResult<LeafT>& out, bool* constantOut, ValueT* firstOut) const {
    const std::int64_t nx = scan_.dims[0], ny = scan_.dims[1];
    bool constant = true;
    ValueT first{};
    bool haveFirst = false;
    for (int z = 0; z < wz; ++z)
      for (int y = 0; y < wy; ++y) {
        const SrcT* row = slab + (static_cast<std::int64_t>(z) * ny + (y0 + y)) * nx + x0;
        for (int x = 0; x < wx; ++x) {
          double v = static_cast<double>(row[x]);
          if constexpr (std::is_floating_point_v<SrcT>) {
            if (!std::isfinite(v)) {
              if (out.nonFinite++ == 0) out.firstNonFinite = ((z0 + z) * ny + (y0 + y)) * nx + (x0 + x);
              v = std::isnan(v) ? nonFinite_[0] : v > 0 ? nonFinite_[1] : nonFinite_[2];
            }
          }
          if (airBelow_ && v < *airBelow_) v = (static_cast<double>(background_) - offset_) * scale_;
          const ValueT stored = toStored(v);
          const double asRead = (static_cast<double>(stored) - offset_) * scale_;
          out.maxError = std::max(out.maxError, std::abs(asRead - v));
          out.minValue = std::min(out.minValue, asRead);
          out.maxValue = std::max(out.maxValue, asRead);
          values[leafOffset(x, y, z)] = stored;
          if (!haveFirst) {
            first = stored;
            haveFirst = true;
          } else if (stored != first) {
            constant = false;
          }
        }
      }
    *constantOut = constant;
    *firstOut = first;
  }

  io::ScanInfo scan_;
  double offset_, scale_;
  ValueT background_;
  std::optional<double> airBelow_;
  std::array<double, 3> nonFinite_;
};

// The stored background: the scan type's (io), in the stored units for integer storage.
template <typename ValueT>
ValueT storedBackground(const io::ScanInfo& scan, double offset, double scale) {
  if constexpr (std::is_integral_v<ValueT>)
    return static_cast<ValueT>(std::clamp(std::round(defaultBackground(scan.type) / scale + offset), 0.0,
                                          static_cast<double>(std::numeric_limits<ValueT>::max())));
  else return static_cast<ValueT>(defaultBackground(scan.type));
}

// An empty fog-volume grid named "density" with the scan's spacing and origin.
template <typename GridT>
typename GridT::Ptr densityGrid(const io::ScanInfo& scan, typename GridT::ValueType background) {
  auto grid = GridT::create(background);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto xform = openvdb::math::Transform::createLinearTransform(openvdb::math::Mat4d::identity());
  xform->preScale(openvdb::Vec3d(scan.spacing[0], scan.spacing[1], scan.spacing[2]));
  xform->postTranslate(openvdb::Vec3d(scan.origin[0], scan.origin[1], scan.origin[2]));
  grid->setTransform(xform);
  return grid;
}

// What the blocks found about the values, merged in block order.
struct IngestTotals {
  double minValue = std::numeric_limits<double>::infinity(), maxValue = -std::numeric_limits<double>::infinity();
  std::int64_t nonFinite = 0, firstNonFinite = -1;
  double maxError = 0.0;

  template <typename LeafT>
  void add(const BlockResult<LeafT>& block) {
    minValue = std::min(minValue, block.minValue);
    maxValue = std::max(maxValue, block.maxValue);
    if (block.nonFinite && (firstNonFinite < 0 || block.firstNonFinite < firstNonFinite))
      firstNonFinite = block.firstNonFinite;
    nonFinite += block.nonFinite;
    maxError = std::max(maxError, block.maxError);
  }
};

// The Volume of an ingested grid: its storage type, the stored units, the totals and the hash.
template <typename GridT>
Volume ingestedVolume(typename GridT::Ptr grid, const io::SliceSource& source, const IngestOptions& options,
                      double offset, double scale, const IngestTotals& totals, std::uint64_t contentHash) {
  auto impl = std::make_shared<Volume::Impl>();
  impl->grid = grid;
  VolumeInfo& info = impl->info;
  info.scan = source.info();
  info.storage = std::is_same_v<GridT, UInt8Grid> ? StorageType::UInt8
                 : std::is_same_v<GridT, UInt16Grid> ? StorageType::UInt16
                                                      : StorageType::Float;
  info.offset = offset;
  info.scale = scale;
  if (options.quantize && info.scan.type == io::VoxelType::Float32) info.quantizationError = totals.maxError;
  info.minValue = totals.minValue;
  info.maxValue = totals.maxValue;
  info.airBelow = options.airBelow;
  info.contentHash = contentHash;
  info.sourcePath = source.path();
  return Volume(impl);
}

}  // namespace ingest_detail

// Slices [bz0 * 8, bz1 * 8) of the scan; the content hash only for the whole scan (bz0 == 0 and
// bz1 == all layers), else onSlab sees each slab's voxels as read. nonFiniteValues: what NaN, +Inf
// and -Inf become when options.nonFinite repairs them; `only`: the blocks built, if given.
template <typename SrcT, typename GridT>
Volume ingestTyped(io::SliceSource& source, const IngestOptions& options, io::Interrupter* progress, double offset,
                   double scale, std::int64_t bz0, std::int64_t bz1, const SlabFn& onSlab,
                   std::array<double, 3> nonFiniteValues, bool report, const BlockSelection* only) {
  using LeafT = typename GridT::TreeType::LeafNodeType;
  using ValueT = typename GridT::ValueType;
  const io::ScanInfo& scan = source.info();
  io::validateScanInfo(source.path(), scan);
  const ValueT background = ingest_detail::storedBackground<ValueT>(scan, offset, scale);
  auto grid = ingest_detail::densityGrid<GridT>(scan, background);

  const std::int64_t nbx = (scan.dims[0] + 7) / 8, nby = (scan.dims[1] + 7) / 8, nbz = (scan.dims[2] + 7) / 8;
  const std::size_t slabVoxels = static_cast<std::size_t>(scan.sliceVoxels() * kLeafDim);
  // One slab buffer and one row of block results per pipeline slot (sparse/slab_pipeline.h); one
  // slot where only selected blocks are built (the read is most of the time, and half the memory).
  using Result = ingest_detail::BlockResult<LeafT>;
  const int slots = only ? 1 : kSlabSlots;
  std::vector<std::vector<SrcT>> buffers(static_cast<std::size_t>(slots), std::vector<SrcT>(slabVoxels));
  std::vector<std::vector<Result>> blocks(static_cast<std::size_t>(slots));
  for (auto& row : blocks) row.resize(static_cast<std::size_t>(nbx * nby));
  ingest_detail::SlabBuilder<SrcT, GridT> builder(scan, offset, scale, background, options.airBelow, nonFiniteValues);

  bz1 = std::min(bz1, nbz);
  const bool whole = bz0 == 0 && bz1 == nbz;
  ContentHash hash(scan, options);
  auto slices = [&](std::int64_t bz) { return std::min<std::int64_t>(kLeafDim, scan.dims[2] - bz * kLeafDim); };

  ingest_detail::IngestTotals totals;
  auto acc = grid->getAccessor();
  if (progress) progress->start("Reading scan");
  // Read (and hash) in z order; build a slab's blocks in parallel; insert in block order, so the
  // tree does not depend on the thread count.
  const auto read = [&](std::int64_t bz, int slot) {
    const std::int64_t nz = slices(bz);
    source.readSlices(bz * kLeafDim, nz, buffers[slot].data());
    const std::size_t slabBytes = static_cast<std::size_t>(nz * scan.sliceVoxels()) * sizeof(SrcT);
    if (whole) hash.update(buffers[slot].data(), slabBytes);
    if (onSlab) onSlab(bz, buffers[slot].data(), slabBytes);
  };
  const auto build = [&](std::int64_t bz, int slot) {
    auto& out = blocks[slot];
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nbx * nby, 16), [&](const auto& r) {
      for (std::int64_t b = r.begin(); b != r.end(); ++b) {
        out[b] = Result();
        if (only && !only->contains(b % nbx, b / nbx, bz)) continue;
        builder.build(buffers[slot].data(), bz * kLeafDim, slices(bz), b % nbx, b / nbx, out[b]);
      }
    });
  };
  const auto insert = [&](std::int64_t bz, int slot) {
    const std::int64_t z0 = bz * kLeafDim;
    for (auto& block : blocks[slot]) {
      totals.add(block);
      if (block.kind == Result::Leaf) acc.addLeaf(block.leaf.release());
      else if (block.kind == Result::Tile) {
        const std::size_t b = static_cast<std::size_t>(&block - blocks[slot].data());
        acc.addTile(1, openvdb::Coord(static_cast<int>((b % nbx) * 8), static_cast<int>((b / nbx) * 8), static_cast<int>(z0)),
                    block.tileValue, true);
      }
    }
    if (progress && progress->wasInterrupted(io::percentOf(bz + 1 - bz0, bz1 - bz0))) throw io::Cancelled();
  };
  runSlabPipeline(bz0, bz1, read, build, insert, slots);
  if (progress) progress->end();
  const std::uint64_t contentHash = whole ? hash.digest() : 0;

  if (totals.nonFinite > 0 && report)
    reportNonFinite(source.path(), scan, options, totals.nonFinite, totals.firstNonFinite);
  return ingest_detail::ingestedVolume<GridT>(grid, source, options, offset, scale, totals, contentHash);
}

}  // namespace ctvdb::sparse
