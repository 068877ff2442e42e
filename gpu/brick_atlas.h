// The brick cache (thesis §3.3): bricks of brickVoxels^3 voxels (default 4^3 leaves = 32^3),
// each with an apron of 2 voxels on every side, packed into one 3D atlas texture in the scan's
// precision (R8, R16 normalized by GL; R32F). With the apron, a trilinear sample and the central-
// difference gradient (samples one voxel either side) anywhere inside a brick read only that
// brick's slot, and equal those of the unbricked scan: the apron holds the neighbouring voxels,
// clamped at the scan's border.
//
// Three textures describe the cache to the shader:
// - the atlas (R8 / R16 / R32F), slot (sx, sy, sz) at texel (sx, sy, sz) * (brickVoxels + 4);
// - the page table (RGBA8UI, one texel a brick of the scan): the slot of the brick that shows it
//   and w = 1 + its level of detail, or w = 0: empty;
// - the occupancy (R8UI, one texel a leaf): 1 where the transfer function makes the leaf visible.
// A transfer-function change calls update() with the new active leaves; bricks already resident
// stay and are not uploaded again. Needs a current GL context.
//
// The GPU memory budget (issue 7): the atlas texture never holds more than budget() bytes (one
// slot at least: a budget below one slot's bytes gets one slot). When the active bricks do not
// fit, coarser levels of detail (sparse/lod_level.h: 2x, 4x, ... per axis) stand in: the finest
// level L at which the active bricks' level-L bricks (each covering 2^L x 2^L x 2^L bricks of the
// scan) fit is taken, and then the level-L bricks nearest the eye are refined back to level L - 1
// while the slots last. Every active brick is shown at some level, so the part is never blank.
// A level-L brick is a brick of the level-L volume (brickVoxels^3 of its voxels, with the apron);
// the shader maps a scan position p to the level's voxel coordinate (p + 0.5) / 2^L - 0.5.
//
// Bricks are chosen by visibility and by the transfer function: with a view frustum (gpu/
// frame_geometry.h), active bricks wholly outside it are culled: not counted against the budget,
// not uploaded, so a zoomed-in view at a small budget shows finer levels. A ray starts at the
// eye inside the frustum and its every sample, gradient and iso-refinement position lies on the
// ray, so no ray reads a culled brick's page-table entry; the test box of a brick is its cell
// grown by the apron (kApron voxels, more than the half voxel by which the shader's position
// clamp moves a sample at the scan's border, and the float rounding). A culled brick's page entry
// stays mapped when the brick is still resident (as any cached brick), else it says empty. The
// atlas is sized for every active brick, culled ones included, where the budget allows, so an
// orbit uploads each brick once and evicts none; under a tight budget it holds what is in view.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "gpu/brick_slots.h"
#include "sparse/volume.h"

namespace ctvdb::render {
struct Frustum;
}  // namespace ctvdb::render

namespace ctvdb::gpu {

struct BrickAtlasStats {
  std::int64_t activeLeaves = 0;
  std::int64_t activeBricks = 0;     // active (by the TF and clip box) and in the view: counted
  std::int64_t culledBricks = 0;     // active but wholly outside the view frustum: not counted
  std::int64_t residentBricks = 0;   // active plus those cached from earlier transfer functions
  std::int64_t uploadedBricks = 0;   // by the last update
  std::int64_t atlasBytes = 0;       // the atlas texture's size
  std::int64_t activeVoxelBytes = 0; // active leaves * 8^3 voxels, in the scan's precision
  std::int64_t budgetBytes = 0;      // the budget the last update ran under (0: none)
  std::int64_t slotBytes = 0;        // one slot, apron included
  std::vector<std::int64_t> bricksAtLevel;  // active bricks of the scan shown at level L (index L)
  int finestLevel() const;           // the finest / coarsest level an active brick is shown at (-1: none)
  int coarsestLevel() const;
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

  // activeLeaves: per 8^3 leaf, in sparse::LeafStats order, 1 if visible. eye: the camera in
  // index space, to rank bricks for the level of detail (nearest finest); null: brick order.
  // view: the view frustum in index space (Frustum::toIndexSpace); null: no culling by the view.
  void update(const std::vector<std::uint8_t>& activeLeaves, const std::array<double, 3>* eye = nullptr,
              const render::Frustum* view = nullptr);
  // Per brick of the scan (brick order): 1 where its test box (cell grown by the apron) is not
  // wholly outside `view` (index space).
  std::vector<std::uint8_t> bricksInView(const render::Frustum& view) const;

  // The budget in bytes for the atlas texture (0: none, the atlas grows as needed). Takes effect
  // at the next update, which then reallocates when the atlas is larger.
  void setBudget(std::int64_t bytes);
  std::int64_t budget() const { return budget_; }
  // The slots the budget allows within GL_MAX_3D_TEXTURE_SIZE.
  std::int64_t maxSlots() const;
  // Per brick of the scan (brick order): the level it is shown at by the last update, -1: none.
  const std::vector<std::int8_t>& brickLevels() const { return levelOfBrick_; }
  // Level `l` of the scan (0: the scan itself), built on first use from level l - 1.
  const sparse::Volume& level(int l);
  int levelsBuilt() const { return static_cast<int>(levels_.size()); }
  // Levels built elsewhere (e.g. loaded from the cache): levels[0] must be the scan's level 1.
  void setLevels(std::vector<sparse::Volume> coarser);

  // The identity layout: every brick of the scan is resident at level 0 in the slot of its own
  // index (the slot grid is the brick grid), so the shader finds a position's slot without the
  // page table (volume_atlas.glsl, ATLAS_IDENTITY; on llvmpipe a page-table fetch is 4-9 % of a
  // dvr sample, bench/RESULTS.md). Taken by update() where allowed, maxSlots() holds every brick
  // and their slots come to at most kIdentityMaxBytes; the page table stays valid (every brick
  // resident, as cached bricks are). All bricks are uploaded by the first update, in view or
  // not, and a TF change uploads nothing. Not allowed: the paged policy whatever the scan's size.
  static constexpr std::int64_t kIdentityMaxBytes = std::int64_t(256) << 20;
  void allowIdentityLayout(bool allowed) { identityAllowed_ = allowed; }
  bool identityLayout() const { return identity_; }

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
  // Precomputed gradients (render::GradientOperator::Precomputed): a second atlas in the same
  // slots, RGBA16F, per texel the GL-normalized differences v(+1) - v(-1) along x, y and z (at
  // level L over 2^L scan voxels: times 1 / 2^L), so that one trilinear fetch of it is the
  // central difference of trilinear samples one voxel either side (linear maps commute; at level
  // 0 the same value, up to half-float rounding). A slot then costs 8 bytes a texel more, within
  // the budget. Returns whether it changed: the atlas is dropped and filled again at the next update.
  bool setGradients(bool on);
  bool gradients() const { return gradients_; }
  unsigned gradientTexture() const { return gradientAtlas_; }
  // What the gradient atlas's texels were divided by: 1 for R8 and R16 (differences of
  // normalized values lie in [-1, 1]), twice the largest |value| for R32F, so that half floats
  // hold every difference of a float scan whatever its units.
  double gradientTexelScale() const;
  const BrickAtlasStats& stats() const { return stats_; }

 private:
  // The steps of update(), in order: the active bricks (by the leaves and the view), their
  // levels (chooseLevels), the keys shown, room for those not resident (evicting, or growing
  // the atlas), their upload, the page table and occupancy.
  std::vector<std::int64_t> markActiveBricks(const std::vector<std::uint8_t>& activeLeaves, const render::Frustum* view);
  std::vector<std::int64_t> shownKeys(const std::vector<std::int64_t>& activeList, std::vector<char>* wanted) const;
  std::vector<std::int64_t> makeRoom(const std::vector<std::int64_t>& keys, const std::vector<char>& wanted);
  void uploadBricks(const std::vector<std::int64_t>& missing);
  void writePageTable();

  void allocate(std::int64_t slots);
  bool identityFits() const;
  void allocateIdentity();  // the identity layout, every brick uploaded
  void dropTextures();  // the atlas and the gradient atlas (the next update allocates again)
  std::array<int, 3> slotCoords(std::int64_t slot) const;
  std::array<int, 3> slotGrid(std::int64_t wanted) const;
  // Level-L bricks per axis, and the key of level-L brick index i.
  std::array<std::int64_t, 3> levelBricks(int l) const;
  std::int64_t key(int l, std::int64_t coarseBrick) const;
  std::int64_t coarseBrick(int l, std::int64_t brick) const;
  void chooseLevels(const std::vector<std::int64_t>& activeList, const std::array<double, 3>* eye);

  sparse::Volume volume_;
  std::vector<sparse::Volume> levels_;     // levels_[0] = the scan
  int brickVoxels_;
  std::int64_t budget_ = 0;
  std::array<int, 3> leaves_{}, bricks_{}, slots_{};
  std::vector<std::int64_t> keyOffset_;    // first key of each level
  BrickSlots slotKeys_;                    // which key (a brick of some level) each slot holds
  std::vector<std::uint8_t> active_;       // per brick, by the last update
  std::vector<std::int8_t> levelOfBrick_;  // per brick, by the last update
  std::vector<std::uint8_t> occupancyOf_;  // the active leaves the occupancy texture was made from
  unsigned atlas_ = 0, pageTable_ = 0, occupancy_ = 0, gradientAtlas_ = 0;
  bool gradients_ = false;
  bool identity_ = false, identityAllowed_ = true;
  BrickAtlasStats stats_;
};

}  // namespace ctvdb::gpu
