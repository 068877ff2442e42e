// Mirrored LH values of the blocks of one grid type (sparse/lh.cpp dispatches on the scan's
// storage type). The definition (sparse/lh_blocks.h) is instantiated once per type, in
// sparse/lh_uint8.cpp, lh_uint16.cpp and lh_float.cpp: the tracers, the heaviest templates of
// ctvdb, compile in three TUs side by side and nowhere else.
#pragma once
#include <cstdint>
#include <memory>

#include "io/progress.h"
#include "sparse/grid_types.h"
#include "sparse/lh.h"
#include "sparse/lh_grid.h"

namespace ctvdb::sparse {

// LH of the blocks of layers [bz0, bz1) of `volume` (which holds them and their halo), `grid`
// being its grid: its grids hold the chunk's own layers only when the chunk is not the whole scan.
// Throws io::Cancelled, keeping nothing.
template <typename GridT>
std::shared_ptr<LhVolume::Impl> lhTyped(const GridT& grid, const Volume& volume, std::int64_t bz0, std::int64_t bz1,
                                        double threshold, const LhOptions& o, io::Interrupter* progress);

#define CTVDB_LH_TYPED(GridT)                                                                                      \
  std::shared_ptr<LhVolume::Impl> lhTyped<GridT>(const GridT&, const Volume&, std::int64_t, std::int64_t, double, \
                                                 const LhOptions&, io::Interrupter*)
extern template CTVDB_LH_TYPED(UInt8Grid);
extern template CTVDB_LH_TYPED(UInt16Grid);
extern template CTVDB_LH_TYPED(FloatGrid);

}  // namespace ctvdb::sparse
