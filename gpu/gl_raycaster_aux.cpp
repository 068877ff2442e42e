// GlRaycaster's aux textures, the LH pair (lh modes) and the feature-size bins (fs modes): the
// finest level and format within what the GPU budget leaves them, downsampled and uploaded in
// slabs, and the per-leaf ranges the culling reads at that level.
#include "gpu/gl_raycaster.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>

#include "gpu/aux_levels.h"
#include "gpu/draw_lock.h"
#include "sparse/lod_level.h"

namespace ctvdb::gpu {

namespace {

GLuint makeDense3D(GLenum internal, const std::array<std::int64_t, 3>& d, bool linear) {
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  if (d[0] > max3d || d[1] > max3d || d[2] > max3d) throw std::runtime_error("the scan exceeds GL_MAX_3D_TEXTURE_SIZE");
  GLuint tex = 0;
  glCreateTextures(GL_TEXTURE_3D, 1, &tex);
  glTextureStorage3D(tex, 1, internal, GLsizei(d[0]), GLsizei(d[1]), GLsizei(d[2]));
  const GLint filter = linear ? GL_LINEAR : GL_NEAREST;
  glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, filter);
  glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, filter);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTextureParameteri(tex, wrap, GL_CLAMP_TO_EDGE);
  return tex;
}

}  // namespace

void GlRaycaster::setLhVolume(const LhPairVolume& lh) { setLhVolume(LhPairVolume(lh)); }

void GlRaycaster::setLhVolume(LhPairVolume&& lh) {
  if (lh.dims != volume_.scan().dims) throw std::invalid_argument("the LH volume does not match the scan");
  if (aux_.kind == AuxKind::LhPair) freeAuxTexture();
  lhVolume_ = std::move(lh);
  lhRanges_.reset();
  ++auxVersion_;
}

void GlRaycaster::setFeatureSize(const SizeBinVolume& bins) { setFeatureSize(SizeBinVolume(bins)); }

void GlRaycaster::setFeatureSize(SizeBinVolume&& bins) {
  if (bins.dims != volume_.scan().dims) throw std::invalid_argument("the feature-size volume does not match the scan");
  if (aux_.kind == AuxKind::SizeBins) freeAuxTexture();
  sizeBins_ = std::move(bins);
  binRanges_.reset();
  ++auxVersion_;
}

void GlRaycaster::freeAuxTexture() {
  const GLuint textures[2] = {lhTexture_, sizeBinTexture_};
  glDeleteTextures(2, textures);
  lhTexture_ = sizeBinTexture_ = 0;
  aux_ = AuxTextureInfo{};
}

// The aux texture of the frame's mode at the finest level (and format) within the room the fixed
// textures and the atlas's share leave; the atlas gets the rest of the budget.
void GlRaycaster::updateAuxTexture(const render::RenderParams& params) {
  const bool lh = render::isLh(params.mode), fs = render::isFs(params.mode);
  if ((aux_.kind == AuxKind::LhPair && !lh) || (aux_.kind == AuxKind::SizeBins && !fs)) freeAuxTexture();
  const GpuMemoryStats m = memoryStats();
  const std::int64_t room = budget_ > 0 ? std::max<std::int64_t>(0, budget_ - m.fixed()) : 0;
  // The atlas keeps half the room, or less where every brick of the scan needs less (the near-
  // cubic slot grid's rounding included): that bound does not change with the TF or the view.
  // One slot at least, the least it draws with.
  const auto& b = atlas_->bricks();
  const std::int64_t allBricks = std::int64_t(b[0]) * b[1] * b[2];
  const std::int64_t slot = atlas_->stats().slotBytes;
  const std::int64_t atlasShare = std::max(slot, std::min(room / 2, (allBricks + allBricks / 8 + 1) * slot));
  const std::int64_t auxRoom = budget_ > 0 ? room - atlasShare : std::numeric_limits<std::int64_t>::max();
  if (lh || fs) {
    const AuxTextureInfo want = auxLevelWithin(lh ? AuxKind::LhPair : AuxKind::SizeBins, auxRoom);
    if (aux_.kind != want.kind || aux_.level != want.level || aux_.format != want.format) {
      freeAuxTexture();
      if (lh) uploadLhPair(want);
      else uploadSizeBins(want);
      aux_.kind = want.kind;
      aux_.level = want.level;
      aux_.format = want.format;
      aux_.bytes = want.bytes;
      ++auxVersion_;
    }
  }
  // The atlas: what is left (one slot at least); no budget, none.
  atlas_->setBudget(budget_ > 0 ? std::max<std::int64_t>(1, room - aux_.bytes) : 0);
}

// The finest (level, format) within room: lh RG32F at level 0, else RG16 at levels 0, 1, ...;
// fs R8UI at levels 0, 1, ...; the coarsest (one voxel) where nothing fits.
AuxTextureInfo GlRaycaster::auxLevelWithin(AuxKind kind, std::int64_t room) const {
  const bool lh = kind == AuxKind::LhPair;
  const auto& dims = volume_.scan().dims;
  const auto voxels = [](const std::array<std::int64_t, 3>& d) { return d[0] * d[1] * d[2]; };
  AuxTextureInfo a;
  a.kind = kind;
  a.format = lh ? AuxFormat::RG32F : AuxFormat::R8UI;
  a.bytes = voxels(dims) * (lh ? 8 : 1);
  if (a.bytes > room && lh) {
    a.format = AuxFormat::RG16;
    a.bytes = voxels(dims) * 4;
  }
  const int perVoxel = lh ? 4 : 1;
  while (a.bytes > room) {
    const auto d = sparse::lodDims(dims, a.level);
    if (d[0] == 1 && d[1] == 1 && d[2] == 1) break;  // the coarsest: one voxel
    ++a.level;
    a.bytes = voxels(sparse::lodDims(dims, a.level)) * perVoxel;
  }
  return a;
}

namespace {

// A dense volume uploaded a slab of about 4 MB at a time, giving the viewer's UI its turn at GL
// between slabs when it waits (gpu/draw_lock.h).
void uploadInSlabs(GLuint texture, const std::array<std::int64_t, 3>& d, GLenum format, GLenum type, const void* data,
                   std::size_t bytesPerVoxel) {
  const std::size_t slice = static_cast<std::size_t>(d[0] * d[1]) * bytesPerVoxel;
  const std::size_t slabBytes = std::size_t(4) << 20;
  const std::int64_t slab = std::max<std::int64_t>(1, static_cast<std::int64_t>(slabBytes / std::max<std::size_t>(1, slice)));
  for (std::int64_t z = 0; z < d[2]; z += slab) {
    const std::int64_t n = std::min(slab, d[2] - z);
    glTextureSubImage3D(texture, 0, 0, 0, GLint(z), GLsizei(d[0]), GLsizei(d[1]), GLsizei(n), format, type,
                        static_cast<const std::uint8_t*>(data) + static_cast<std::size_t>(z) * slice);
    drawLock().yieldIfWaiting();
  }
}

}  // namespace

void GlRaycaster::uploadLhPair(const AuxTextureInfo& want) {
  if (!lhVolume_) throw std::logic_error("lh mode without an LH volume (setLhVolume)");
  const double vmin = volume_.info().minValue, vmax = volume_.info().maxValue;
  std::optional<LhPairVolume> coarse;
  for (int l = 0; l < want.level; ++l) coarse = downsampleLhPair(coarse ? *coarse : *lhVolume_);
  const LhPairVolume& v = coarse ? *coarse : *lhVolume_;
  const bool rg16 = want.format == AuxFormat::RG16;
  lhTexture_ = makeDense3D(rg16 ? GL_RG16 : GL_RG32F, v.dims, true);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (rg16) {
    const std::vector<std::uint16_t> q = quantizeLhPair(v, vmin, vmax);
    uploadInSlabs(lhTexture_, v.dims, GL_RG, GL_UNSIGNED_SHORT, q.data(), 2 * sizeof(std::uint16_t));
    aux_.maxError = lhQuantizationError(vmin, vmax);
  } else {
    uploadInSlabs(lhTexture_, v.dims, GL_RG, GL_FLOAT, v.values.data(), 2 * sizeof(float));
  }
  lhRanges_ = lhLeafRangesAtLevel(v, want.level, volume_.scan().dims);
  aux_.dims = v.dims;
}

void GlRaycaster::uploadSizeBins(const AuxTextureInfo& want) {
  if (!sizeBins_) throw std::logic_error("fs mode without a feature size (setFeatureSize)");
  std::optional<SizeBinVolume> coarse;
  for (int l = 0; l < want.level; ++l) coarse = downsampleSizeBins(coarse ? *coarse : *sizeBins_);
  const SizeBinVolume& v = coarse ? *coarse : *sizeBins_;
  sizeBinTexture_ = makeDense3D(GL_R8UI, v.dims, false);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  uploadInSlabs(sizeBinTexture_, v.dims, GL_RED_INTEGER, GL_UNSIGNED_BYTE, v.bins.data(), 1);
  binRanges_ = sizeBinLeafRangesAtLevel(v, want.level, volume_.scan().dims);
  aux_.dims = v.dims;
}

}  // namespace ctvdb::gpu
