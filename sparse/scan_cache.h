// The leaf statistics and histograms of a scan, cached beside it (as the thesis does) and keyed
// by the scan's content, so a second open skips the analysis. Where the scan's folder is
// read-only the cache goes to $XDG_CACHE_HOME/ctvdb (default ~/.cache/ctvdb). A cache that does
// not match its scan, or is corrupt, is ignored and rebuilt; a cache that cannot be written is
// only a warning.
#pragma once
#include <optional>
#include <string>

#include "io/progress.h"
#include "sparse/histogram.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct ScanAnalysis {
  LeafStats stats;
  Histograms histograms;
  bool fromCache = false;
  std::string cachePath;  // where it was loaded from or stored to; empty if nowhere
};

class ScanCache {
 public:
  explicit ScanCache(bool enabled = true) : enabled_(enabled) {}
  bool enabled() const { return enabled_; }
  // The cache file beside the scan, and the one in the user's cache folder.
  static std::string besidePath(const Volume& volume);
  static std::string userPath(const Volume& volume);
  std::optional<ScanAnalysis> load(const Volume& volume) const;
  // Returns the path written, or empty if neither place could be written.
  std::string store(const Volume& volume, const ScanAnalysis& analysis) const;

 private:
  bool enabled_;
};

// Loads the analysis from the cache, or computes it (leaf statistics, then histograms) and stores it.
ScanAnalysis analyzeScan(const Volume& volume, const ScanCache& cache, io::Interrupter* progress = nullptr);
// The same over chunks (one window at a time); keyed and stored like the whole-scan analysis.
ScanAnalysis analyzeScan(ScanChunks& chunks, const ChunkPlan& plan, const ScanCache& cache,
                         io::Interrupter* progress = nullptr);

// The binary format, exposed for tests: serialize and parse with the key of `volume`.
std::string serializeAnalysis(const Volume& volume, const ScanAnalysis& analysis);
std::optional<ScanAnalysis> parseAnalysis(const Volume& volume, const std::string& bytes);

}  // namespace ctvdb::sparse
