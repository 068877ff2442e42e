// One TBB pass over the scan's 8^3 blocks (OpenVDB leaves, tiles and background alike): per block
// the min and max density (as read) and the max gradient magnitude (world units).
// These are the thesis's block statistics for culling and the feature-size pre-discard.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "io/progress.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct LeafStats {
  std::array<std::int64_t, 3> blocks{0, 0, 0};
  std::vector<float> minValue;     // per block, index (bz*by_count + by)*bx_count + bx
  std::vector<float> maxValue;
  std::vector<float> maxGradient;
  double gradientMax = 0.0;        // the largest gradient magnitude in the scan, exactly

  std::int64_t index(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    return (bz * blocks[1] + by) * blocks[0] + bx;
  }
  std::int64_t size() const { return blocks[0] * blocks[1] * blocks[2]; }
  bool operator==(const LeafStats& o) const {
    return blocks == o.blocks && minValue == o.minValue && maxValue == o.maxValue && maxGradient == o.maxGradient &&
           gradientMax == o.gradientMax;
  }
};

LeafStats computeLeafStats(const Volume& volume, io::Interrupter* progress = nullptr);
// The same, bit for bit, one chunk window (with one layer of halo) at a time.
LeafStats computeLeafStats(ScanChunks& chunks, const ChunkPlan& plan, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
