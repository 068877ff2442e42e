// The ingest of one pair of source type and grid type (sparse/ingest.cpp dispatches on the scan's
// voxel type). Its definition (sparse/ingest_slabs.h) is instantiated once per pair, in
// sparse/ingest_uint8.cpp, ingest_uint16.cpp and ingest_float.cpp: the slab builders, the
// heaviest templates of the ingest, compile in three TUs side by side and nowhere else.
#pragma once
#include <array>
#include <cstdint>

#include "sparse/block_selection.h"
#include "sparse/grid_types.h"
#include "sparse/ingest.h"

namespace ctvdb::sparse {

// Slices [bz0 * 8, bz1 * 8) of the scan; the content hash only for the whole scan (bz0 == 0 and
// bz1 == all layers), else onSlab sees each slab's voxels as read. nonFiniteValues: what NaN, +Inf
// and -Inf become when options.nonFinite repairs them. `only`, if given: the blocks built; the
// others are left out (background), and the value range is that of the blocks built.
template <typename SrcT, typename GridT>
Volume ingestTyped(io::SliceSource& source, const IngestOptions& options, io::Interrupter* progress, double offset,
                   double scale, std::int64_t bz0, std::int64_t bz1, const SlabFn& onSlab,
                   std::array<double, 3> nonFiniteValues = {0.0, 0.0, 0.0}, bool report = true,
                   const BlockSelection* only = nullptr);

// The pairs ingest reads: uint8 into UInt8Grid, int16 (offset) and uint16 into UInt16Grid, float32
// into FloatGrid or (quantized) UInt16Grid.
#define CTVDB_INGEST_TYPED(SrcT, GridT)                                                                          \
  Volume ingestTyped<SrcT, GridT>(io::SliceSource&, const IngestOptions&, io::Interrupter*, double, double, \
                                  std::int64_t, std::int64_t, const SlabFn&, std::array<double, 3>, bool,      \
                                  const BlockSelection*)
extern template CTVDB_INGEST_TYPED(std::uint8_t, UInt8Grid);
extern template CTVDB_INGEST_TYPED(std::int16_t, UInt16Grid);
extern template CTVDB_INGEST_TYPED(std::uint16_t, UInt16Grid);
extern template CTVDB_INGEST_TYPED(float, UInt16Grid);
extern template CTVDB_INGEST_TYPED(float, FloatGrid);

}  // namespace ctvdb::sparse
