// The leaf statistics and histograms of a scan, cached beside it (as the thesis does) and keyed
// by the scan's content, so a second open skips the analysis. Where the scan's folder is
// read-only the cache goes to $XDG_CACHE_HOME/ctvdb (default ~/.cache/ctvdb). A cache that does
// not match its scan, or is corrupt, is ignored and rebuilt; a cache that cannot be written is
// only a warning.
//
// On a cache miss the analysis also builds every coarser level of detail of the scan (sparse/
// lod_level.h, for the GL raycaster's atlas budget) and stores them with sparse/lod_cache.h, so a
// later render or viewer finds them; on a hit it builds only the levels that are missing (an
// earlier --no-lod or cancelled run; a corrupt or mismatched level counts as missing) and opens
// the others' headers only. ScanCache(enabled, false) (--no-lod) skips all of that, and a
// disabled cache (--no-cache) stores no levels either.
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
  int levelsStored = 0;   // coarser levels of detail built and stored by this call
};

class ScanCache {
 public:
  // levels: build and store the levels of detail on a miss (only when enabled).
  explicit ScanCache(bool enabled = true, bool levels = true) : enabled_(enabled), levels_(levels) {}
  bool enabled() const { return enabled_; }
  bool levels() const { return enabled_ && levels_; }
  // The cache file beside the scan, and the one in the user's cache folder.
  static std::string besidePath(const Volume& volume);
  static std::string userPath(const Volume& volume);
  std::optional<ScanAnalysis> load(const Volume& volume) const;
  // Returns the path written, or empty if neither place could be written.
  std::string store(const Volume& volume, const ScanAnalysis& analysis) const;

 private:
  bool enabled_;
  bool levels_;
};

// Loads the analysis from the cache, or computes it (leaf statistics, then histograms) and stores
// it; then builds and stores the levels of detail not in the cache yet (when cache.levels()).
ScanAnalysis analyzeScan(const Volume& volume, const ScanCache& cache, io::Interrupter* progress = nullptr);
// The same over chunks (one window at a time); keyed and stored like the whole-scan analysis.
// Level 1 is built window by window (sparse/lod_level.h), the coarser ones from it in memory.
ScanAnalysis analyzeScan(ScanChunks& chunks, const ChunkPlan& plan, const ScanCache& cache,
                         io::Interrupter* progress = nullptr);

// The binary format, exposed for tests: serialize and parse with the key of `volume`.
std::string serializeAnalysis(const Volume& volume, const ScanAnalysis& analysis);
std::optional<ScanAnalysis> parseAnalysis(const Volume& volume, const std::string& bytes);

}  // namespace ctvdb::sparse
