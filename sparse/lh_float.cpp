// lhTyped for FloatGrid scans (sparse/lh_typed.h).
#include "sparse/lh_blocks.h"

namespace ctvdb::sparse {

template CTVDB_LH_TYPED(FloatGrid);

}  // namespace ctvdb::sparse
