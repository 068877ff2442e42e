// ingestTyped for float32 scans, quantized or not (sparse/ingest_typed.h).
#include "sparse/ingest_slabs.h"

namespace ctvdb::sparse {

template CTVDB_INGEST_TYPED(float, UInt16Grid);
template CTVDB_INGEST_TYPED(float, FloatGrid);

}  // namespace ctvdb::sparse
