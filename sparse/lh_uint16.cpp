// lhTyped for UInt16Grid scans (sparse/lh_typed.h).
#include "sparse/lh_blocks.h"

namespace ctvdb::sparse {

template CTVDB_LH_TYPED(UInt16Grid);

}  // namespace ctvdb::sparse
