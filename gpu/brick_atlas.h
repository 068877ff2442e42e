// The brick cache (thesis §3.3): bricks of brickVoxels^3 voxels (default 4^3 leaves = 32^3),
// each with an apron of 2 voxels on every side, packed into one 3D atlas texture in the scan's
// precision (R8, R16 normalized by GL; R32F). With the apron, a trilinear sample and the central-
// difference gradient (samples one voxel either side) anywhere inside a brick read only that
// brick's slot, and equal those of the unbricked scan: the apron holds the neighbouring voxels,
// clamped at the scan's border.
//
// Three textures describe the cache to the shader:
// - the atlas (R8 / R16 / R32F), slot (sx, sy, sz) at texel (sx, sy, sz) * (brickVoxels + 4);
// - the page table (RGBA8UI, one texel a brick): the brick's slot and w = 1, or w = 0: empty;
// - the occupancy (R8UI, one texel a leaf): 1 where the transfer function makes the leaf visible.
// A transfer-function change calls update() with the new active leaves; bricks already resident
// stay and are not uploaded again. Needs a current GL context.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "sparse/volume.h"

namespace ctvdb::gpu {

struct BrickAtlasStats {
  std::int64_t activeLeaves = 0;
  std::int64_t activeBricks = 0;
  std::int64_t residentBricks = 0;   // active plus those cached from earlier transfer functions
  std::int64_t uploadedBricks = 0;   // by the last update
  std::int64_t atlasBytes = 0;       // the atlas texture's size
  std::int64_t activeVoxelBytes = 0; // active leaves * 512 voxels, in the scan's precision
  double overhead() const { return activeVoxelBytes ? double(atlasBytes) / double(activeVoxelBytes) - 1.0 : 0.0; }
};

class BrickAtlas {
 public:
  static constexpr int kApron = 2;

  // brickVoxels: a multiple of 8 (a whole number of leaves per side).
  explicit BrickAtlas(const sparse::Volume& volume, int brickVoxels = 32);
  ~BrickAtlas();
  BrickAtlas(const BrickAtlas&) = delete;
  BrickAtlas& operator=(const BrickAtlas&) = delete;

  // activeLeaves: per 8^3 leaf, in sparse::LeafStats order, 1 if visible.
  void update(const std::vector<std::uint8_t>& activeLeaves);

  int brickVoxels() const { return brickVoxels_; }
  int slotStride() const { return brickVoxels_ + 2 * kApron; }
  const std::array<int, 3>& bricks() const { return bricks_; }
  const std::array<int, 3>& leaves() const { return leaves_; }
  std::array<int, 3> atlasSize() const;  // texels
  // Texel value (GL-normalized for R8/R16) times this is the stored value.
  double texelScale() const;
  unsigned atlasTexture() const { return atlas_; }
  unsigned pageTableTexture() const { return pageTable_; }
  unsigned occupancyTexture() const { return occupancy_; }
  const BrickAtlasStats& stats() const { return stats_; }

 private:
  void allocate(std::int64_t slots);
  void upload(std::int64_t brick, std::int64_t slot);
  std::array<int, 3> slotCoords(std::int64_t slot) const;

  sparse::Volume volume_;
  int brickVoxels_;
  std::array<int, 3> leaves_{}, bricks_{}, slots_{};
  std::int64_t capacity_ = 0;
  std::vector<std::int64_t> slotOfBrick_;  // -1: not resident
  std::vector<std::int64_t> brickOfSlot_;  // -1: free
  std::vector<std::uint8_t> active_;       // per brick, by the last update
  unsigned atlas_ = 0, pageTable_ = 0, occupancy_ = 0;
  BrickAtlasStats stats_;
};

}  // namespace ctvdb::gpu
