// Leaf statistics while a scan streams by (issue 18): per 8^3 block the min and max value as read
// and the largest gradient magnitude, computed from the slabs ingest reads, row by row along x
// (so the loops vectorize), instead of a second pass over the tree. Bit for bit what
// computeLeafStats gives over the tree (sparse/leaf_stats.h; tests/sparse/slab_stats_test.cpp),
// for integer scans stored as read: uint8, uint16, int16 (+32768), without --air. Other scans
// (float, --air) take the tree pass. No OpenVDB here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "io/scan_info.h"

namespace ctvdb::sparse {

// The statistics of block layers [firstLayer, firstLayer + layers) of a scan, in LeafStats's
// block order (one layer after the other), and the largest gradient magnitude among them.
struct LayerStats {
  std::int64_t firstLayer = 0, layers = 0;
  std::vector<float> minValue, maxValue, maxGradient;
  double gradientMax = 0.0;
  bool covers(std::int64_t bz0, std::int64_t bz1) const { return bz0 >= firstLayer && bz1 <= firstLayer + layers; }
};

class SlabStats {
 public:
  // True when the scan's voxels are stored as read (so statistics of the slabs are the tree's).
  static bool streams(const io::ScanInfo& scan, bool airBelow);
  // For slabs (block layers) [bz0, bz1) of `scan`, added in z order.
  static std::unique_ptr<SlabStats> create(const io::ScanInfo& scan, std::int64_t bz0, std::int64_t bz1);
  virtual ~SlabStats() = default;
  // Slab bz's voxels as read: 8 slices (fewer for the scan's last), x fastest.
  virtual void add(std::int64_t bz, const void* slab) = 0;
  // The layers whose statistics are exact: those whose gradient neighbours were added or lie
  // outside the scan (a window's halo layers are not).
  virtual LayerStats finish() = 0;
  // add() as ingest's onSlab hook (sparse/ingest.h: SlabFn's signature).
  std::function<void(std::int64_t, const void*, std::size_t)> hook() {
    return [this](std::int64_t bz, const void* data, std::size_t) { add(bz, data); };
  }
};

}  // namespace ctvdb::sparse
