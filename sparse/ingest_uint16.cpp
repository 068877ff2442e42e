// ingestTyped for int16 and uint16 scans (sparse/ingest_typed.h).
#include "sparse/ingest_slabs.h"

namespace ctvdb::sparse {

template CTVDB_INGEST_TYPED(std::int16_t, UInt16Grid);
template CTVDB_INGEST_TYPED(std::uint16_t, UInt16Grid);

}  // namespace ctvdb::sparse
