// Levels of detail for the GPU brick cache (issue 7): when the active bricks do not fit the atlas
// budget, coarser levels stand in for them. Level 0 is the scan; level L + 1 is level L
// downsampled 2x per axis: dims ceil(d / 2), each voxel the mean of the (up to 2 x 2 x 2) voxels
// of the finer level it covers, in the finer level's stored units (rounded to nearest for the
// integer types), spacing doubled, origin at the centre of the voxels it covers. The coarse level
// is built slab by slab through sparse::ingest, so it is never held densely, and it keeps the
// finer level's storage type (so the same texel scale and offset apply). Parallel; the result
// does not depend on the thread count.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "io/progress.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

class ScanChunks;
struct ChunkPlan;

// The next coarser level of `finer`. Throws io::Cancelled when the interrupter asks.
Volume buildLodLevel(const Volume& finer, io::Interrupter* progress = nullptr);
// Level 1 of a scan worked on in chunks: the windows of `chunks` are read in z order, each a
// whole number of pairs of 8-slice block layers (so every coarse slice's two fine slices are in one
// window), starting with the plan's chunks and stretched by a layer where a chunk ends on an odd
// layer. Never more than one window in memory. Bit for bit buildLodLevel of the whole scan (voxels,
// tiles, value range, content hash, name).
Volume buildLodLevel(ScanChunks& chunks, const ChunkPlan& plan, io::Interrupter* progress = nullptr);

// The number of coarser levels a scan of `dims` has: down to the first level one brick of
// brickVoxels^3 covers (lodLevels(dims).size() - 1; 0 for a scan one brick covers).
int coarserLevelCount(const std::array<std::int64_t, 3>& dims, int brickVoxels = 32);

// The dims of level `level` of a scan of `dims` (ceil(d / 2^level) per axis).
std::array<std::int64_t, 3> lodDims(const std::array<std::int64_t, 3>& dims, int level);

// What the levels of a scan are, for `ctvdb info`: dims and the bricks of brickVoxels^3 that cover
// each, from level 0 down to the first level one brick covers.
struct LodLevelInfo {
  int level = 0;
  std::array<std::int64_t, 3> dims{0, 0, 0};
  std::int64_t bricks = 0;
};
std::vector<LodLevelInfo> lodLevels(const std::array<std::int64_t, 3>& dims, int brickVoxels = 32);

}  // namespace ctvdb::sparse
