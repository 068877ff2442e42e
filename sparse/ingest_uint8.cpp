// ingestTyped for uint8 scans (sparse/ingest_typed.h).
#include "sparse/ingest_slabs.h"

namespace ctvdb::sparse {

template CTVDB_INGEST_TYPED(std::uint8_t, UInt8Grid);

}  // namespace ctvdb::sparse
