// Feature size (thesis §3.5.1): every voxel gets the size of the region it belongs to, 0 when
// the region is smaller than the minimum pore size (untagged, noise) and kTooBig when it is larger
// than the maximum (the part, the air).
//
// The thesis grows homogeneous cores against their running mean (pass 1), then grows border
// voxels by the gradient threshold and merges them with the sized cores they reach (pass 2). Both
// passes join neighbouring voxels of one material; ctvdb states that directly and so runs them
// as one parallel union-find that is independent of any seed order:
//   - a voxel's material class comes from the thresholds between the histogram's material peaks
//     (the ISO-50 levels), so a core and the border shell on its side of the boundary share a
//     class while the shell on the other side joins the other material: a pore one voxel under
//     the surface stays apart from the outside air, where a gradient-grown border would join them;
//   - the block pre-discard is exact: a leaf whose min and max fall in one class is one node of
//     the union-find (all its voxels join), with no per-voxel work;
//   - 6-connected (default) or 26-connected.
// Regions are numbered by their first voxel in block order, so the result is the same for any
// thread count, and the cost is linear in the voxels, whatever the maximum pore size.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "io/progress.h"
#include "sparse/block_labels.h"
#include "sparse/leaf_layout.h"
#include "sparse/leaf_stats.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

constexpr float kTooBig = -1.0f;

struct FeatureSizeOptions {
  std::vector<double> thresholds;  // class thresholds (values as read), ascending; required
  std::int64_t minSize = 3;        // voxels; smaller regions stay untagged
  std::int64_t maxSize = 10240;    // voxels; larger regions are too big
  bool connectivity26 = false;
  bool histogram = true;           // also build the density x feature-size histogram (a pass over the voxels)
};

struct Region {
  std::int64_t size = 0;       // voxels
  int materialClass = 0;       // 0 = air-like
  bool touchesBorder = false;  // reaches the edge of the scan
};

class FeatureSize {
 public:
  const FeatureSizeOptions& options() const { return options_; }
  const std::vector<Region>& regions() const { return regions_; }
  const std::array<std::int64_t, 3>& dims() const { return dims_; }
  const std::array<std::int64_t, 3>& blocks() const { return blocks_; }

  // The region of voxel (i,j,k) inside the scan.
  std::uint32_t regionOf(std::int64_t i, std::int64_t j, std::int64_t k) const {
    assert(i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2]);
    const std::int64_t b = (blockOf(k) * blocks_[1] + blockOf(j)) * blocks_[0] + blockOf(i);
    return nodeRegion_[nodeOf(b, leafOffset(inBlock(i), inBlock(j), inBlock(k)))];
  }
  // The union-find node of voxel o (leafOffset) of block b.
  std::uint32_t nodeOf(std::int64_t b, int o) const {
    const std::uint32_t labels = labelIndex_[b];
    const std::uint32_t node = nodeOffset_[b] + (labels == kUniformBlock ? 0u : mixedLabels_[labels][o]);
    assert(node < nodeRegion_.size());
    return node;
  }
  // The region of every voxel of block b is regionOfBlock(b) when the block is uniform.
  bool blockIsUniform(std::int64_t b) const { return labelIndex_[b] == kUniformBlock; }
  std::uint32_t regionOfBlock(std::int64_t b) const { return nodeRegion_[nodeOffset_[b]]; }
  // Block b's union-find nodes, [first, last): its voxels' regions are nodeRegion_[first ... last).
  std::array<std::size_t, 2> nodesOfBlock(std::int64_t b) const {
    const std::size_t last = static_cast<std::size_t>(b) + 1 < nodeOffset_.size() ? nodeOffset_[b + 1] : nodeRegion_.size();
    return {nodeOffset_[b], last};
  }
  // Whether every voxel of block b has one tag (a uniform block, or one whose regions share a tag,
  // as the too-big air and the too-big part on either side of the surface), and that tag.
  bool blockTag(std::int64_t b, float* tag) const;
  // 0 untagged, the size in voxels, or kTooBig.
  float tag(std::uint32_t region) const {
    const std::int64_t s = regions_[region].size;
    if (s < options_.minSize) return 0.0f;
    if (s > options_.maxSize) return kTooBig;
    return static_cast<float>(s);
  }
  float featureSize(std::int64_t i, std::int64_t j, std::int64_t k) const { return tag(regionOf(i, j, k)); }
  // The density x feature-size histogram: x the density bin, y 0 untagged, 255 too big, and
  // 1 + floor((size - min) * 254 / (max - min + 1)) for tagged sizes. Index y * 256 + x.
  const std::vector<std::uint64_t>& histogram() const { return histogram_; }
  static int sizeBin(float tag, std::int64_t minSize, std::int64_t maxSize);
  // The memory of the blocks' voxel labels (the part that grows with the part's surface).
  std::int64_t labelBytes() const;

  // Filled by computeFeatureSize.
  FeatureSizeOptions options_;
  std::array<std::int64_t, 3> dims_{}, blocks_{};
  std::vector<std::uint32_t> nodeOffset_;                  // per block: its first node
  static constexpr std::uint32_t kUniformBlock = 0xFFFFFFFFu;
  std::vector<std::uint32_t> labelIndex_;                   // per block: its labels in mixedLabels_, or kUniformBlock
  std::vector<BlockLabels> mixedLabels_;                    // per block of several regions: its voxels' nodes
  std::vector<std::uint32_t> nodeRegion_;                   // per node: its region
  std::vector<Region> regions_;
  std::vector<std::uint64_t> histogram_;
};

FeatureSize computeFeatureSize(const Volume& volume, const LeafStats& stats, const FeatureSizeOptions& options,
                               io::Interrupter* progress = nullptr);
// The same, bit for bit, reading one chunk window at a time: the regions inside each block need
// only the block's voxels, the merge across block (and chunk) faces is one union-find over the
// blocks' regions with no voxels in memory, and the histogram is a second pass over the chunks.
// The labels themselves (a label per voxel of the blocks that hold two classes, bit-packed at the
// width of the block's region count: sparse/block_labels.h; a few words per block) stay in memory.
FeatureSize computeFeatureSize(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                               const FeatureSizeOptions& options, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
