// The GL raycaster (thesis ch. 3): single-pass raycasting of a sparse::Volume through the brick
// cache, every mode of gpu/render_params.h, empty-space skipping over invisible leaves and
// bricks, early ray termination, opacity correction, jitter, illuminated clipping. Renders into
// its own framebuffer object, so it works with any current GL 4.5 context (EGL or GLFW).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpu/aux_volumes.h"
#include "gpu/block_culling_lh_fs.h"
#include "gpu/brick_atlas.h"
#include "gpu/gpu_memory.h"
#include "gpu/program_cache.h"
#include "gpu/reference_raycaster.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "sparse/leaf_stats.h"
#include "sparse/volume.h"

namespace ctvdb::gpu {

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

  // The LH pair of the lh modes (thesis §3.4.2): one dense RG32F 3D texture of the values as read
  // (not bricked; 8 bytes a voxel, outside the atlas budget), GL_LINEAR, clamp to edge. The lh
  // modes classify by the 2D TF and upload only the bricks of the leaves it makes visible
  // (gpu/block_culling_lh_fs.h), as do the fs modes.
  void setLhVolume(const LhPairVolume& lh);
  void setLhVolume(const sparse::LhVolume& lh) { setLhVolume(denseLhPair(lh)); }
  // The feature-size bins of the fs modes (thesis §3.5.2): one dense R8UI 3D texture of
  // FeatureSize::sizeBin per voxel, read nearest (texelFetch). Pores: the 2D TF; the rest: the 1D TF.
  void setFeatureSize(const SizeBinVolume& bins);
  void setFeatureSize(const sparse::FeatureSize& fs) { setFeatureSize(denseSizeBins(fs)); }

  // Culling by the transfer function (on by default). Off: every leaf is active (for tests and
  // benchmarks; the image does not change).
  void setCulling(bool enabled) { culling_ = enabled; }
  bool culling() const { return culling_; }
  // The atlas's GPU memory budget in bytes (gpu/brick_atlas.h; 0: none). The default is
  // defaultAtlasBudget(gpuMemory()): 3/4 of the free memory where the driver tells it, else 512 MiB.
  void setAtlasBudget(std::int64_t bytes);
  std::int64_t atlasBudget() const { return atlas_->budget(); }
  const GpuMemoryInfo& gpuMemory() const { return gpuMemory_; }

  // Draws the frame into the framebuffer object (no read-back). The lh (fs) modes throw
  // std::logic_error without an LH volume (feature size).
  void draw(const RenderParams& params);
  // Draws and reads back RGBA8, top row first.
  Image render(const RenderParams& params);

  const BrickAtlas& atlas() const { return *atlas_; }
  BrickAtlas& atlas() { return *atlas_; }
  ProgramCache& programs() { return programs_; }

 private:
  void updateActiveLeaves(const RenderParams& params);
  void updatePreintegration(const RenderParams& params);
  void resizeTarget(int width, int height);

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
  std::optional<LhLeafRanges> lhRanges_;         // lh modes' per-leaf ranges
  std::optional<SizeBinLeafRanges> binRanges_;   // fs modes'
  int auxVersion_ = 0;
  bool culling_ = true;
  GpuMemoryInfo gpuMemory_;
  int targetWidth_ = 0, targetHeight_ = 0;
  std::string activeKey_;  // what the atlas's active leaves were computed for
  int tfVersion_ = 0;
};

// The fragment shader composed for these parameters (ctvdb render --dump-shader).
std::string composedShaderSource(const RenderParams& params);

}  // namespace ctvdb::gpu
