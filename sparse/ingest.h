// Builds a Volume from a SliceSource, slab by slab (8 slices, one leaf thick): each slab's 8^3
// blocks become leaves, tiles or nothing in parallel, so the scan is never held densely.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "io/progress.h"
#include "io/slice_source.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

class BlockSelection;

struct IngestOptions {
  // Values below this (as read) are clamped to the background. Lossy; info() records it.
  std::optional<double> airBelow;
  // Float scans only: store as uint16, (v - vmin) / step rounded, step = (vmax - vmin) / 65535.
  // Lossy; the largest error is recorded and reported. Reads the scan twice (min/max first).
  bool quantize = false;
  // Float scans: what to do with NaN and Inf voxels. Refuse (the default) throws InputError with
  // their count and the first one's position; Zero stores 0 for them; Clamp stores +Inf as the
  // largest finite value of the scan and -Inf and NaN as the smallest (a second read of the scan
  // finds them). Repairs print "warning: FILE: N voxels are NaN or Inf ..." to stderr.
  enum class NonFinite { Refuse, Zero, Clamp } nonFinite = NonFinite::Refuse;
};

// Throws io::InputError for bad data (truncation, NaN or Inf in float scans) and io::Cancelled.
Volume ingest(io::SliceSource& source, const IngestOptions& options = {}, io::Interrupter* progress = nullptr);

// Slices [z0 / 8 * 8, z1) only, whole slabs (a window of a scan worked on in chunks): the Volume has
// the scan's dims and transform and a tree of just those slices; its minValue and maxValue are
// those slices', its contentHash 0. onSlab, if given, sees each slab's voxels as read (before any
// conversion) in z order: layer bz, its bytes. Not with --quantize on float scans (InputError).
// `only`, if given, names the blocks built (sparse/block_selection.h); the rest of the slices'
// blocks are left out, and minValue and maxValue are those of the blocks built.
using SlabFn = std::function<void(std::int64_t bz, const void* data, std::size_t bytes)>;
Volume ingestSlices(io::SliceSource& source, const IngestOptions& options, std::int64_t z0, std::int64_t z1,
                    const SlabFn& onSlab = {}, io::Interrupter* progress = nullptr,
                    const BlockSelection* only = nullptr);

// A float scan's range over its finite voxels ({0, 0} when none is finite) and its NaN and Inf
// voxels: their count and the first one's linear index (x fastest). Read slice by slice, one slice
// in memory: the first pass of --quantize and --nonfinite clamp. Throws InputError for scans that
// are not float32.
struct FloatRange {
  double lo = 0.0, hi = 0.0;
  std::int64_t nonFinite = 0, firstNonFinite = -1;
};
FloatRange scanFloatRange(io::SliceSource& source, io::Interrupter* progress = nullptr);

// What ingest does with `count` NaN or Inf voxels (none: nothing): with NonFinite::Refuse throws
// InputError with their count and the first one's position; else prints the repair's warning.
void reportNonFinite(const std::string& path, const io::ScanInfo& scan, const IngestOptions& options,
                     std::int64_t count, std::int64_t first);

// A window of a float scan with --quantize or --nonfinite clamp (any options, in fact), given the
// whole scan's `range` from scanFloatRange: the same voxels as ingest stores for those slices. It
// neither refuses nor reports NaN and Inf: the caller does, once (reportNonFinite).
Volume ingestSlices(io::SliceSource& source, const IngestOptions& options, std::int64_t z0, std::int64_t z1,
                    const FloatRange& range, const SlabFn& onSlab = {}, io::Interrupter* progress = nullptr,
                    const BlockSelection* only = nullptr);

// The content hash of a scan (Volume::info().contentHash): XXH3 over the dims, the type, the
// options that change the voxels, then every slab's voxels as read, in z order.
class ContentHash {
 public:
  ContentHash(const io::ScanInfo& scan, const IngestOptions& options);
  ~ContentHash();
  ContentHash(const ContentHash&) = delete;
  ContentHash& operator=(const ContentHash&) = delete;
  void update(const void* data, std::size_t bytes);
  std::uint64_t digest() const;

 private:
  void* state_;
};

// The background used for a scan of this type, as a value as read (0 for all types).
double defaultBackground(io::VoxelType type);

}  // namespace ctvdb::sparse
