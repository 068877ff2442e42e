// Opens any scan ctvdb reads: .vdb straight into a tree, everything else through its io/ reader
// and ingest.
#pragma once
#include <string>

#include "io/progress.h"
#include "io/raw_reader.h"
#include "sparse/ingest.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct LoadOptions {
  io::RawOptions raw;      // for headerless raw files
  IngestOptions ingest;
};

// Throws io::InputError naming the file and the problem.
Volume loadScan(const std::string& path, const LoadOptions& options = {}, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
