// The values a trilinear sample can read, per 8^3 leaf: the exact range for block culling
// (gpu/block_culling.h). The raycaster gives a sample at index position p (clamped to the scan)
// to leaf floor(p) >> 3, and the sample blends voxels floor(p) and floor(p) + 1 along each axis.
// So the samples of leaf b read voxels 8b .. 8b + 8 per axis: the leaf's own 8^3 and the first
// layer of its upper neighbours (+x, +y, +z, their edges and corner), clamped to the scan. Using
// that support instead of the 26 neighbours' ranges leaves out the shell of air leaves around
// the material that no sample of theirs can see. No GL here.
#pragma once
#include "gpu/block_culling.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"

namespace ctvdb::gpu {

// Per leaf (LeafStats order), the min and max of the values as read over its samples' support;
// the leaf's own range comes from `stats`, the upper layer from the scan's tree.
BlockRanges sampleSupportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats);

// The same for a pre-integrated segment of at most a voxel a step on every axis (stepVoxels <= 1):
// it blends the values from the sample one step back to the sample, so its leaf's samples reach
// voxels 8b - 1 .. 8b + 9.
BlockRanges segmentSupportRanges(const sparse::Volume& volume, const sparse::LeafStats& stats);

}  // namespace ctvdb::gpu
