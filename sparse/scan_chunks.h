// Out-of-core preprocessing: a scan worked on in chunks, z slabs of whole 8^3 blocks (block
// layers), each read with a halo of neighbouring layers, so that the tree never has to be in
// memory at once. A ScanChunks hands out a Volume that holds (at least) the slices a chunk needs:
//   - memoryChunks: the scan is in memory; every window is the whole Volume (no copy);
//   - vdbFileChunks: a .vdb written by ctvdb, opened once with OpenVDB's delayed loading: the
//     grid's topology is read once (every leaf's voxels stay in the file), and each window copies
//     its slices' leaves and loads them, so only the window's voxels are read, and freed with the
//     window. The file's mapped pages that a read touches are given back as it goes
//     (sparse/mapped_pages.h), so resident memory holds the topology and one window.
// Algorithms that take a ScanChunks and a ChunkPlan (leaf statistics, histograms, feature size,
// pores) give the same result, bit for bit, as one whole pass: each block is computed from its
// own voxels and a halo wide enough for its stencil, and results merge in block order.
// No OpenVDB in this header.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/progress.h"
#include "io/sub_progress.h"
#include "sparse/block_selection.h"
#include "sparse/parallel_cancel.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct ChunkPlan {
  std::vector<std::array<std::int64_t, 2>> chunks;  // block layers [bz0, bz1) each chunk owns, in z order
  std::int64_t blockLayers = 0;                     // layers a chunk owns (the last may own fewer)
  std::int64_t windowBytes = 0;                     // the estimated memory of one window, halo included
  bool fits = true;                                 // false: even one layer and its halo exceed the budget
  bool whole() const { return chunks.size() <= 1; }
};

// The memory of one 8^3 block of a window (its leaf, its node and the per-block tables), and
// the memory the chunked algorithms keep for every block of the scan (statistics, labels).
std::int64_t windowBytesPerBlock(const VolumeInfo& info);
std::int64_t scanBytesPerBlock();

// Chunks as thick as the budget allows, given `haloLayers` layers of halo on each side, after
// `openBytes` that the source keeps while it is open (ScanChunks::openBytes).
ChunkPlan planChunks(const VolumeInfo& info, std::int64_t budgetBytes, std::int64_t haloLayers = 1,
                     std::int64_t openBytes = 0);
// One chunk over the whole scan.
ChunkPlan wholeScanPlan(const VolumeInfo& info);
// Chunks of exactly `layers` block layers (tests).
ChunkPlan fixedChunkPlan(const VolumeInfo& info, std::int64_t layers);

class ScanChunks {
 public:
  virtual ~ScanChunks() = default;
  // The scan's info, as a Volume whose grid holds no voxels (the cache key, derived settings,
  // the transform for exports). For memoryChunks it is the Volume itself.
  virtual const Volume& header() const = 0;
  // A Volume holding every voxel of slices [z0, z1) (clamped to the scan), maybe more.
  virtual Volume window(std::int64_t z0, std::int64_t z1) = 0;
  // A Volume holding at least the `only` blocks of slices [z0, z1), for reads of those blocks
  // alone: a source that reads the scan again builds (or loads) just those. Here: window().
  virtual Volume selectedWindow(std::int64_t z0, std::int64_t z1, const BlockSelection& /*only*/) {
    return window(z0, z1);
  }
  virtual bool inMemory() const = 0;
  // False while the header's value range and content hash are not known yet: a scan read
  // straight from its reader learns them in its first pass over every slab (leaf statistics).
  virtual bool complete() const { return true; }
  // Work a source must do before its first window, with progress and cancel: the first pass of a
  // float scan read with --quantize or --nonfinite clamp (its range). window() does it if not done.
  virtual void prepare(io::Interrupter* /*progress*/) {}
  // The memory this source keeps while it is open, whatever the window: a .vdb's topology (the
  // master tree of out-of-core leaves) and the mapped pages a read touches between releases.
  virtual std::int64_t openBytes() const { return 0; }
  // The job is done with the voxels: the source lets go of them, so that what comes after (the
  // exports) does not sit on top of the tree. A scan in memory drops its reference to the tree,
  // which is freed where nothing else holds that Volume; header() keeps the info, the transform
  // and the grid's type, with no voxels. No window() after this.
  virtual void releaseVoxels() {}
};

std::unique_ptr<ScanChunks> memoryChunks(const Volume& volume);
// Throws io::InputError when the file is not readable or not one of ctvdb's own .vdb files
// (a foreign FloatGrid has no recorded dims; load it whole with loadScan instead). Reads the
// header only; the topology is read with the first window.
std::unique_ptr<ScanChunks> vdbFileChunks(const std::string& path);

// The window of chunk c with `haloLayers` block layers of halo on each side, in slices.
std::array<std::int64_t, 2> chunkWindow(const VolumeInfo& info, const std::array<std::int64_t, 2>& chunk,
                                        std::int64_t haloLayers);

// Visits the plan's chunks in z order: fn(chunk, sub) with the chunk's share of `progress` (null
// when progress is); asks `progress` before and after each chunk, and throws io::Cancelled when
// it asks to stop.
template <typename Fn>
void forEachChunk(const ChunkPlan& plan, io::Interrupter* progress, Fn&& fn) {
  const std::int64_t count = static_cast<std::int64_t>(plan.chunks.size());
  for (std::int64_t c = 0; c < count; ++c) {
    const int lo = static_cast<int>(100 * c / count), hi = static_cast<int>(100 * (c + 1) / count);
    io::SubProgress sub(progress, lo, hi);
    throwIfInterrupted(sub.get(), 0);
    fn(plan.chunks[c], sub.get());
    throwIfInterrupted(sub.get(), 100);
  }
}

// Visits the plan's chunks in z order: fn(chunk, window, progress) with the window of the chunk
// and `haloLayers` of halo, and the chunk's share of `progress` (null when progress is). Asks
// `progress` before reading each window and after each chunk, and throws io::Cancelled when it
// asks to stop (fn's own parallel loops ask it too: cancellableFor).
template <typename Fn>
void forEachChunkWindow(ScanChunks& chunks, const ChunkPlan& plan, std::int64_t haloLayers, io::Interrupter* progress,
                        Fn&& fn) {
  const VolumeInfo& info = chunks.header().info();
  forEachChunk(plan, progress, [&](const std::array<std::int64_t, 2>& chunk, io::Interrupter* sub) {
    const auto w = chunkWindow(info, chunk, haloLayers);
    fn(chunk, chunks.window(w[0], w[1]), sub);
  });
}

// As forEachChunkWindow with no halo, for a pass that needs the voxels of some blocks only: out
// of core, once the source has been read through, each chunk's window holds the blocks
// select(chunk) names (a BlockSelection of the chunk's layers), and fn(chunk, window, only, sub)
// gets that selection; in memory (or before that) the whole window, and only is null.
template <typename Select, typename Fn>
void forEachSelectedChunkWindow(ScanChunks& chunks, const ChunkPlan& plan, io::Interrupter* progress, Select&& select,
                                Fn&& fn) {
  const VolumeInfo& info = chunks.header().info();
  forEachChunk(plan, progress, [&](const std::array<std::int64_t, 2>& chunk, io::Interrupter* sub) {
    const auto w = chunkWindow(info, chunk, 0);
    if (chunks.inMemory() || !chunks.complete()) {
      fn(chunk, chunks.window(w[0], w[1]), static_cast<const BlockSelection*>(nullptr), sub);
    } else {
      const BlockSelection only = select(chunk);
      fn(chunk, chunks.selectedWindow(w[0], w[1], only), &only, sub);
    }
  });
}

}  // namespace ctvdb::sparse
