// Opens any scan ctvdb reads: .vdb straight into a tree, everything else through its io/ reader
// and ingest.
#pragma once
#include <string>

#include "io/open_scan.h"
#include "io/progress.h"
#include "io/raw_reader.h"
#include "sparse/ingest.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct LoadOptions {
  io::RawOptions raw;        // for headerless raw files
  IngestOptions ingest;
  io::SourceOptions source;  // --spacing, --origin, --endian, --series, crop and downsample (io/open_scan.h)
};

// Throws io::InputError naming the file and the problem.
Volume loadScan(const std::string& path, const LoadOptions& options = {}, io::Interrupter* progress = nullptr);

// A scan opened for preprocessing within a memory budget (bytes). A scan whose tree (at most every
// block a leaf) and working tables would exceed the budget is worked on out of core, in chunks
// planned by planChunks: a .vdb written by ctvdb over the delay-loaded file (vdbFileChunks), any
// other scan straight from its reader (sourceChunks). Anything else is
// loaded whole (loadScan) and worked on as one chunk. `note` says which, for the user.
// A scan worked on in chunks straight from its reader, never as a whole tree: each window is
// ingested from the reader (ingestSlices), the last few slabs kept so that overlapping halos are
// not read twice. Every pass reads the file again. The first pass (leaf statistics) learns the
// value range and the content hash (complete() turns true). A float scan with --quantize or
// --nonfinite clamp first reads the whole scan once for its range (prepare, or the first window).
std::unique_ptr<ScanChunks> sourceChunks(const std::string& path, const LoadOptions& options = {});

struct OpenedScan {
  std::unique_ptr<ScanChunks> chunks;
  ChunkPlan plan;
  std::string note;
};
// haloLayers: the widest halo the work will read (lhHaloLayers for LH), so that its windows stay
// within the budget.
OpenedScan openScanWithin(const std::string& path, const LoadOptions& options, std::int64_t budgetBytes,
                          io::Interrupter* progress = nullptr, std::int64_t haloLayers = 1);

}  // namespace ctvdb::sparse
