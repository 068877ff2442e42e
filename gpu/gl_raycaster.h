// The GL raycaster (thesis ch. 3): single-pass raycasting of a sparse::Volume through the brick
// cache, every mode of render/render_params.h, empty-space skipping over invisible leaves and
// bricks, early ray termination, opacity correction, jitter, illuminated clipping. Renders into
// its own framebuffer object, so it works with any current GL 4.5 context (EGL or GLFW).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpu/aux_texture.h"
#include "gpu/aux_volumes.h"
#include "gpu/block_culling.h"
#include "gpu/block_culling_lh_fs.h"
#include "gpu/brick_atlas.h"
#include "gpu/gpu_memory.h"
#include "gpu/program_cache.h"
#include "gpu/raycast_frame.h"
#include "gpu/reference_raycaster.h"
#include "io/transfer_function_1d.h"
#include "render/frame_geometry.h"
#include "io/transfer_function_2d.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"

namespace ctvdb::gpu {

// What the GPU holds for a GlRaycaster, in bytes: the atlas, the page table (4 B a brick), the
// occupancy (1 B a leaf), the lookup tables (1D TF 4 KiB, 2D TF 1 MiB, and the pre-integration
// table's 1 MiB, counted whether or not a pre-integrated frame made it yet) and the aux texture of
// the lh / fs modes. Not counted: the frame's colour target (width x height x 4 B) and the program.
struct GpuMemoryStats {
  std::int64_t atlas = 0, pageTable = 0, occupancy = 0, lookupTables = 0, aux = 0;
  std::int64_t budget = 0;  // the GPU budget (0: none)
  std::int64_t fixed() const { return pageTable + occupancy + lookupTables; }
  std::int64_t total() const { return atlas + fixed() + aux; }
};

class GlRaycaster {
 public:
  // A GL 4.5 context must be current. brickVoxels: the cache's brick side (a multiple of 8).
  GlRaycaster(const sparse::Volume& volume, const sparse::LeafStats& stats, int brickVoxels = 32);
  ~GlRaycaster();
  GlRaycaster(const GlRaycaster&) = delete;
  GlRaycaster& operator=(const GlRaycaster&) = delete;

  // Without a transfer function, iso surfaces are white and the dvr modes see nothing.
  void setTransferFunction(const io::TransferFunction1D& tf);
  // The 2D (density x gradient magnitude) transfer function of the gm2d modes; without one they
  // see nothing. Uploaded as a 256 x 256 RGBA32F texture (GL_LINEAR, clamp to edge).
  void setTransferFunction2D(const io::TransferFunction2D& tf);

  // The LH pair of the lh modes (thesis §3.4.2): one dense 3D texture (not bricked), GL_LINEAR,
  // clamp to edge: RG32F of the values as read (8 bytes a voxel) when the budget has room, else
  // RG16 and coarser levels (gpu/aux_levels.h, see setAtlasBudget). The lh modes classify by the
  // 2D TF and upload only the bricks of the leaves it makes visible (gpu/block_culling_lh_fs.h),
  // as do the fs modes. The volume is kept (a copy; the rvalue overload moves it) and uploaded by
  // the first lh frame.
  void setLhVolume(const LhPairVolume& lh);
  void setLhVolume(LhPairVolume&& lh);
  void setLhVolume(const sparse::LhVolume& lh) { setLhVolume(denseLhPair(lh)); }
  // The feature-size bins of the fs modes (thesis §3.5.2): one dense R8UI 3D texture of
  // FeatureSize::sizeBin per voxel, read nearest (texelFetch), or a coarser level of it (the
  // largest pore bin, so no pore is lost). Pores: the 2D TF; the rest: the 1D TF.
  void setFeatureSize(const SizeBinVolume& bins);
  void setFeatureSize(SizeBinVolume&& bins);
  void setFeatureSize(const sparse::FeatureSize& fs) { setFeatureSize(denseSizeBins(fs)); }

  // Culling by the transfer function (on by default). Off: every leaf is active (for tests and
  // benchmarks; the image does not change).
  void setCulling(bool enabled) { culling_ = enabled; }
  bool culling() const { return culling_; }
  // Culling by the view frustum (on by default; gpu/brick_atlas.h): bricks wholly outside the
  // view are not counted against the budget nor uploaded. Off: every active brick counts (the
  // image does not change where the budget holds them all).
  void setFrustumCulling(bool enabled) { frustumCulling_ = enabled; }
  bool frustumCulling() const { return frustumCulling_; }

  // The GPU memory budget in bytes (0: none) for everything the raycaster puts on the GPU
  // (GpuMemoryStats: the atlas, page table, occupancy, lookup tables and aux texture; the name
  // is the atlas's, which takes most of it). The default is defaultAtlasBudget(gpuMemory()): 3/4
  // of the free memory where the driver tells it, else 512 MiB. Of the room the fixed textures
  // leave, the atlas keeps a share: half, or what every brick of the scan at level 0 needs where
  // that is less (so the share depends neither on the TF nor on the view), one slot at least. The aux texture of the
  // frame's mode (only that one is on the GPU) takes what fits in the rest: the LH pair as RG32F
  // at full resolution, else RG16 at the finest level that fits; the size bins at the finest
  // level that fits. The atlas then takes all the room the aux texture left (gpu/brick_atlas.h's
  // levels of detail). The total stays within the budget unless the budget is below the fixed
  // textures plus one atlas slot plus the coarsest aux level (the least the raycaster draws with).
  void setAtlasBudget(std::int64_t bytes);
  std::int64_t atlasBudget() const { return budget_; }
  const render::GpuMemoryInfo& gpuMemory() const { return gpuMemory_; }
  // What the GPU holds now (after the last frame).
  GpuMemoryStats memoryStats() const;
  const AuxTextureInfo& auxTexture() const { return aux_; }

  // Draws the frame into the framebuffer object (no read-back). The lh (fs) modes throw
  // std::logic_error without an LH volume (feature size).
  void draw(const render::RenderParams& params);
  // Draws and reads back RGBA8, top row first.
  Image render(const render::RenderParams& params);

  const BrickAtlas& atlas() const { return *atlas_; }
  BrickAtlas& atlas() { return *atlas_; }
  ProgramCache& programs() { return programs_; }

 private:
  // The steps of draw(), in order.
  void requireAuxVolume(const render::RenderParams& params) const;
  void updateAuxTexture(const render::RenderParams& params);
  void updateActiveLeaves(const render::RenderParams& params);
  void updatePreintegration(const render::RenderParams& params);
  void resizeTarget(int width, int height);
  void bindUnits(const render::RenderParams& params, const render::FrameGeometry& g);
  void drawFullscreenTriangle(const render::RenderParams& params, const render::FrameGeometry& g);
  RayBox occupiedBox(const render::RenderParams& params, const RayBox& box) const;

  // updateAuxTexture's parts: the finest level and format within `room` bytes, and the uploads.
  AuxTextureInfo auxLevelWithin(AuxKind kind, std::int64_t room) const;
  void uploadLhPair(const AuxTextureInfo& want);
  void uploadSizeBins(const AuxTextureInfo& want);
  void freeAuxTexture();
  // updateActiveLeaves' parts: what the active leaves depend on, the leaves the clip box
  // reaches, and the leaves the mode's transfer function makes visible.
  std::string activeLeavesKey(const render::RenderParams& params,
                              const std::array<std::array<std::int64_t, 3>, 2>& reached) const;
  std::array<std::array<std::int64_t, 3>, 2> reachedLeaves(const render::RenderParams& params) const;
  std::vector<std::uint8_t> visibleLeaves(const render::RenderParams& params) const;
  enum class Support { Samples, Segments, Neighbours };
  static Support cullingSupport(const render::RenderParams& params);
  std::array<float, 3> isoColour(const render::RenderParams& params) const;

  sparse::Volume volume_;
  sparse::LeafStats stats_;
  std::unique_ptr<BrickAtlas> atlas_;
  ProgramCache programs_;
  std::optional<io::TransferFunction1D> tf_;
  std::vector<std::array<float, 4>> table_;
  std::vector<std::array<float, 4>> table2d_;  // 256 x 256, index gBin * 256 + dBin
  unsigned tf2dTexture_ = 0;
  unsigned lhTexture_ = 0, sizeBinTexture_ = 0;  // lh / fs modes; 0: not set
  int tf2dVersion_ = 0;
  unsigned tfTexture_ = 0, fbo_ = 0, colour_ = 0, vao_ = 0;
  unsigned preintTexture_ = 0;  // pre-integrated dvr modes, built for preintKey_
  std::string preintKey_;
  std::optional<LhPairVolume> lhVolume_;         // lh modes' pair, full resolution
  std::optional<SizeBinVolume> sizeBins_;        // fs modes' bins
  AuxTextureInfo aux_;                           // what lhTexture_ / sizeBinTexture_ hold
  std::optional<LhLeafRanges> lhRanges_;         // lh modes' per-leaf ranges, of the texture's level
  std::optional<SizeBinLeafRanges> binRanges_;   // fs modes'
  std::optional<BlockRanges> supportRanges_;     // iso, 1D TF and gm2d modes' per-leaf ranges (gpu/sample_support.h)
  std::optional<BlockRanges> segmentRanges_;     // pre-integrated 1D TF modes' at a step of a voxel at most
  int auxVersion_ = 0;
  bool culling_ = true;
  bool frustumCulling_ = true;
  std::int64_t budget_ = 0;
  std::vector<std::uint8_t> activeLeaves_;  // by the TF and clip box, for activeKey_
  std::array<std::array<std::int64_t, 3>, 2> activeBounds_{};  // the first and last active leaf per axis (last < first: none)
  std::vector<std::uint8_t> inView_;        // bricks in the view frustum at the last atlas update
  std::string eyeKey_;
  render::GpuMemoryInfo gpuMemory_;
  int targetWidth_ = 0, targetHeight_ = 0;
  std::string activeKey_;  // what the atlas's active leaves were computed for
  int tfVersion_ = 0;
};

// The fragment shader composed for these parameters (ctvdb render --dump-shader).
std::string composedShaderSource(const render::RenderParams& params);

}  // namespace ctvdb::gpu
