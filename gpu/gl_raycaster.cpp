#include "gpu/gl_raycaster.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "gpu/block_culling.h"
#include "gpu/block_culling_2d.h"
#include "gpu/leaf_size.h"
#include "gpu/preintegration.h"
#include "gpu/sample_support.h"
#include "gpu/raycast_frame.h"
#include "gpu/raycast_program.h"
#include "render/frame_geometry.h"

namespace ctvdb::gpu {
namespace {

double normalizedDensity(double v, double vmin, double vmax) {
  return vmax > vmin ? (v - vmin) / (vmax - vmin) : 0.0;
}

// The table's colour at normalized density t, linear between entry centres (as GL_LINEAR).
std::array<float, 3> tableColour(const std::vector<std::array<float, 4>>& table, double t) {
  const double x = std::clamp(t, 0.0, 1.0) * (table.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), table.size() - 2);
  const double f = x - i;
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<float>((1 - f) * table[i][k] + f * table[i + 1][k]);
  return c;
}


}  // namespace

std::string composedShaderSource(const render::RenderParams& params) { return composeShader(raycastFragmentRecipe(params)).source; }

GlRaycaster::GlRaycaster(const sparse::Volume& volume, const sparse::LeafStats& stats, int brickVoxels)
    : volume_(volume), stats_(stats), atlas_(std::make_unique<BrickAtlas>(volume, brickVoxels)) {
  glCreateVertexArrays(1, &vao_);
  glCreateTextures(GL_TEXTURE_1D, 1, &tfTexture_);
  glTextureStorage1D(tfTexture_, 1, GL_RGBA32F, 256);
  glTextureParameteri(tfTexture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tfTexture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tfTexture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  table_.assign(256, {0, 0, 0, 0});
  glTextureSubImage1D(tfTexture_, 0, 0, 256, GL_RGBA, GL_FLOAT, table_.data());
  constexpr int n = io::kTf2dSize;
  glCreateTextures(GL_TEXTURE_2D, 1, &tf2dTexture_);
  glTextureStorage2D(tf2dTexture_, 1, GL_RGBA32F, n, n);
  glTextureParameteri(tf2dTexture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tf2dTexture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tf2dTexture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tf2dTexture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  table2d_.assign(static_cast<std::size_t>(n) * n, {0, 0, 0, 0});
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(tf2dTexture_, 0, 0, 0, n, n, GL_RGBA, GL_FLOAT, table2d_.data());
  gpuMemory_ = queryGpuMemory();
  budget_ = render::defaultAtlasBudget(gpuMemory_);
}

GlRaycaster::~GlRaycaster() {
  glDeleteFramebuffers(1, &fbo_);
  const GLuint textures[6] = {colour_, tfTexture_, tf2dTexture_, lhTexture_, sizeBinTexture_, preintTexture_};
  glDeleteTextures(6, textures);
  glDeleteVertexArrays(1, &vao_);
}

void GlRaycaster::setTransferFunction(const io::TransferFunction1D& tf) {
  tf_ = tf;
  table_ = tf.lookupTable(volume_.info().minValue, volume_.info().maxValue, 256);
  glTextureSubImage1D(tfTexture_, 0, 0, 256, GL_RGBA, GL_FLOAT, table_.data());
  ++tfVersion_;
}

void GlRaycaster::setAtlasBudget(std::int64_t bytes) {
  budget_ = std::max<std::int64_t>(0, bytes);
  activeKey_.clear();
}

GpuMemoryStats GlRaycaster::memoryStats() const {
  GpuMemoryStats m;
  const auto& b = atlas_->bricks();
  const auto& l = atlas_->leaves();
  m.atlas = atlas_->atlasTexture() ? atlas_->stats().atlasBytes : 0;
  m.pageTable = std::int64_t(b[0]) * b[1] * b[2] * 4;
  m.occupancy = std::int64_t(l[0]) * l[1] * l[2];
  m.lookupTables = 256 * 16 + 2 * std::int64_t(io::kTf2dSize) * io::kTf2dSize * 16;
  m.aux = aux_.bytes;
  m.budget = budget_;
  return m;
}

void GlRaycaster::setTransferFunction2D(const io::TransferFunction2D& tf) {
  constexpr int n = io::kTf2dSize;
  table2d_ = tf.lookupTable();
  glTextureSubImage2D(tf2dTexture_, 0, 0, 0, n, n, GL_RGBA, GL_FLOAT, table2d_.data());
  ++tf2dVersion_;
}

// What the active leaves were computed for: the culling input of the mode (TF versions, iso
// value, aux texture), the leaves the clip box reaches and the atlas's budget.
std::string GlRaycaster::activeLeavesKey(const render::RenderParams& params,
                                         const std::array<std::array<std::int64_t, 3>, 2>& reached) const {
  using C = render::Classification;
  char buffer[160];
  std::string key;
  if (!culling_) {
    key = "all";
  } else {
    switch (render::modeInfo(params.mode).classification) {
      case C::IsoSurface:
        std::snprintf(buffer, sizeof(buffer), "iso:%.17g", params.isoValue);
        key = buffer;
        break;
      case C::Tf1d: {
        static const char* const kSupport[] = {"tf:", "tf-segments:", "tf-neighbours:"};  // by Support
        key = kSupport[static_cast<int>(cullingSupport(params))] + std::to_string(tfVersion_);
        break;
      }
      case C::DensityGradient: key = "tf2d:" + std::to_string(tf2dVersion_); break;
      case C::LhPair: key = "lh:" + std::to_string(tf2dVersion_) + ":" + std::to_string(auxVersion_); break;
      case C::FeatureSize:
        key = "fs:" + std::to_string(tf2dVersion_) + ":" + std::to_string(tfVersion_) + ":" + std::to_string(auxVersion_);
        break;
    }
  }
  const auto& lo = reached[0];
  const auto& hi = reached[1];
  std::snprintf(buffer, sizeof(buffer), "|%lld,%lld,%lld-%lld,%lld,%lld|budget:%lld", (long long)lo[0], (long long)lo[1],
                (long long)lo[2], (long long)hi[0], (long long)hi[1], (long long)hi[2], (long long)atlas_->budget());
  return key + buffer;
}

// The leaves the (clipped) ray box reaches, with a voxel to spare: the first and last per axis
// (last < first: none).
std::array<std::array<std::int64_t, 3>, 2> GlRaycaster::reachedLeaves(const render::RenderParams& params) const {
  const auto& dims = volume_.scan().dims;
  std::array<std::array<std::int64_t, 3>, 2> r{};
  for (int a = 0; a < 3; ++a) {
    double c0 = 0, c1 = double(dims[a] - 1);
    if (params.clip.enabled) {
      c0 = std::max(c0, std::min(params.clip.min[a], params.clip.max[a]));
      c1 = std::min(c1, std::max(params.clip.min[a], params.clip.max[a]));
    }
    r[0][a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(c0 - 1.5)), 0, dims[a] - 1) >> kLeafLog2;
    r[1][a] = c1 < c0 ? -1 : std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(c1 + 1.5)), 0, dims[a] - 1) >> kLeafLog2;
  }
  return r;
}

namespace {

// The first and last leaf per axis with active[leaf] != 0 (last < first: none).
std::array<std::array<std::int64_t, 3>, 2> leafBounds(const std::vector<std::uint8_t>& active,
                                                     const std::array<int, 3>& n) {
  std::array<std::array<std::int64_t, 3>, 2> r{{{n[0], n[1], n[2]}, {-1, -1, -1}}};
  std::size_t i = 0;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x, ++i) {
        if (!active[i]) continue;
        const std::int64_t c[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          r[0][a] = std::min(r[0][a], c[a]);
          r[1][a] = std::max(r[1][a], c[a]);
        }
      }
  return r;
}

}  // namespace

// The box a visible sample can lie in: the ray box cut to the active leaves' cells, with a voxel
// to spare (a sample belongs to the leaf of its position clamped to the scan, so the border
// leaves' cells reach the volume's faces). The ray box itself without skipping, which samples
// the empty space too; a box behind the camera where no leaf is active.
RayBox GlRaycaster::occupiedBox(const render::RenderParams& params, const RayBox& box) const {
  if (!params.skipping) return box;
  const auto& scan = volume_.scan();
  const auto& lo = activeBounds_[0];
  const auto& hi = activeBounds_[1];
  RayBox occupied = box;
  bool empty = false;
  for (int a = 0; a < 3; ++a) {
    if (hi[a] < lo[a]) {
      empty = true;
      break;
    }
    const double first = double(lo[a] << kLeafLog2) - 1.0, last = double((hi[a] + 1) << kLeafLog2) + 1.0;
    occupied.lo[a] = std::max(box.lo[a], scan.origin[a] + first * scan.spacing[a]);
    occupied.hi[a] = std::min(box.hi[a], scan.origin[a] + last * scan.spacing[a]);
    empty = empty || !(occupied.lo[a] <= occupied.hi[a]);
  }
  if (empty) {
    const render::FrameGeometry g = render::frameGeometry(scan, params);
    for (int a = 0; a < 3; ++a) occupied.lo[a] = occupied.hi[a] = g.eye[a] - 1e6 * g.forward[a];
  }
  return occupied;
}

// What a 1D TF mode's culling tests a leaf over: its samples' support; with pre-integration, the
// segment's, which reaches back a step (at most a voxel on every axis when stepVoxels <= 1: the
// step is stepVoxels times the smallest spacing), else the 26 neighbours (a step of up to 8 voxels).
GlRaycaster::Support GlRaycaster::cullingSupport(const render::RenderParams& params) {
  if (!(params.preintegrated && render::supportsPreintegration(params.mode))) return Support::Samples;
  return params.stepVoxels <= 1.0 ? Support::Segments : Support::Neighbours;
}

// Per leaf, 1 where the mode's transfer function (or iso value) can make a sample visible.
std::vector<std::uint8_t> GlRaycaster::visibleLeaves(const render::RenderParams& params) const {
  using C = render::Classification;
  const double vmin = volume_.info().minValue, vmax = volume_.info().maxValue;
  const auto& n = atlas_->leaves();
  if (!culling_) return std::vector<std::uint8_t>(static_cast<std::size_t>(n[0]) * n[1] * n[2], 1);
  std::vector<float> alpha(table_.size());
  for (std::size_t i = 0; i < table_.size(); ++i) alpha[i] = table_[i][3];
  switch (render::modeInfo(params.mode).classification) {
    case C::IsoSurface: return activeBlocksIso(*supportRanges_, params.isoValue);
    case C::Tf1d:
      switch (cullingSupport(params)) {
        case Support::Samples: return activeBlocks(*supportRanges_, OpacitySat1D(alpha), vmin, vmax);
        case Support::Segments: return activeBlocks(*segmentRanges_, OpacitySat1D(alpha), vmin, vmax);
        case Support::Neighbours: return activeBlocks(neighbourhoodRanges(stats_), OpacitySat1D(alpha), vmin, vmax);
      }
      break;
    case C::DensityGradient:
      return activeBlocksGm(stats_, *supportRanges_, upperNeighbourMax(stats_, stats_.maxGradient),
                            OpacitySat2D(lutAlpha(table2d_)), vmin, vmax);
    case C::LhPair:
      if (!lhRanges_) throw std::logic_error("lh mode without an LH volume (setLhVolume)");
      return activeBlocksLh(stats_, *lhRanges_, OpacitySat2D(lutAlpha(table2d_)), vmin, vmax);
    case C::FeatureSize:
      if (!binRanges_) throw std::logic_error("fs mode without a feature size (setFeatureSize)");
      return activeBlocksFs(stats_, *binRanges_, OpacitySat2D(lutAlpha(table2d_)), OpacitySat1D(alpha), vmin, vmax);
  }
  throw std::logic_error("a classification without culling");
}

void GlRaycaster::updateActiveLeaves(const render::RenderParams& params) {
  const auto reached = reachedLeaves(params);
  const std::string key = activeLeavesKey(params, reached);
  // Levels of detail are ranked by the distance to the eye: with more than one level in use, a
  // camera move (by a brick or more) chooses again; so does a change of the bricks in view.
  const render::FrameGeometry g = render::frameGeometry(volume_.scan(), params);
  std::array<double, 3> eye;
  for (int a = 0; a < 3; ++a) eye[a] = (g.eye[a] - volume_.scan().origin[a]) / volume_.scan().spacing[a];
  std::string eyeKey;
  if (atlas_->stats().coarsestLevel() > 0) {
    char buffer[96];
    std::snprintf(buffer, sizeof(buffer), "|eye:%lld,%lld,%lld", (long long)std::floor(eye[0] / atlas_->brickVoxels()),
                  (long long)std::floor(eye[1] / atlas_->brickVoxels()), (long long)std::floor(eye[2] / atlas_->brickVoxels()));
    eyeKey = buffer;
  }
  render::Frustum view;
  std::vector<std::uint8_t> inView;
  if (frustumCulling_) {
    view = render::viewFrustum(g).toIndexSpace(volume_.scan().origin, volume_.scan().spacing);
    inView = atlas_->bricksInView(view);
  }
  if (key == activeKey_) {
    if (inView == inView_ && eyeKey == eyeKey_) return;
    atlas_->update(activeLeaves_, &eye, frustumCulling_ ? &view : nullptr);
    inView_ = std::move(inView);
    eyeKey_ = eyeKey;
    return;
  }
  const auto classification = render::modeInfo(params.mode).classification;
  if (culling_ && !supportRanges_ &&
      (classification == render::Classification::IsoSurface || classification == render::Classification::Tf1d ||
       classification == render::Classification::DensityGradient))
    supportRanges_ = sampleSupportRanges(volume_, stats_);
  if (culling_ && !segmentRanges_ && classification == render::Classification::Tf1d &&
      cullingSupport(params) == Support::Segments)
    segmentRanges_ = segmentSupportRanges(volume_, stats_);
  std::vector<std::uint8_t> active = visibleLeaves(params);
  const auto& n = atlas_->leaves();
  const auto& lo = reached[0];
  const auto& hi = reached[1];
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x)
        if (x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1] || z < lo[2] || z > hi[2])
          active[static_cast<std::size_t>((z * n[1] + y) * n[0] + x)] = 0;
  atlas_->update(active, &eye, frustumCulling_ ? &view : nullptr);
  activeBounds_ = leafBounds(active, n);
  activeLeaves_ = std::move(active);
  activeKey_ = key;
  inView_ = std::move(inView);
  eyeKey_ = eyeKey;
}

void GlRaycaster::updatePreintegration(const render::RenderParams& params) {
  char key[96];
  std::snprintf(key, sizeof(key), "%d:%.17g", tfVersion_, params.stepVoxels);
  if (preintTexture_ && preintKey_ == key) return;
  if (!preintTexture_) {
    glCreateTextures(GL_TEXTURE_2D, 1, &preintTexture_);
    glTextureStorage2D(preintTexture_, 1, GL_RGBA32F, 256, 256);
    glTextureParameteri(preintTexture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(preintTexture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(preintTexture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(preintTexture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  const auto table = preintegrationTable(table_, params.stepVoxels);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(preintTexture_, 0, 0, 0, 256, 256, GL_RGBA, GL_FLOAT, table.data());
  preintKey_ = key;
}

void GlRaycaster::resizeTarget(int width, int height) {
  if (width == targetWidth_ && height == targetHeight_ && fbo_) return;
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (colour_) glDeleteTextures(1, &colour_);
  glCreateTextures(GL_TEXTURE_2D, 1, &colour_);
  glTextureStorage2D(colour_, 1, GL_RGBA8, width, height);
  glCreateFramebuffers(1, &fbo_);
  glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, colour_, 0);
  if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("the raycaster's framebuffer is incomplete");
  targetWidth_ = width;
  targetHeight_ = height;
}

void GlRaycaster::requireAuxVolume(const render::RenderParams& params) const {
  if (render::isLh(params.mode) && !lhVolume_) throw std::logic_error("lh mode without an LH volume (setLhVolume)");
  if (render::isFs(params.mode) && !sizeBins_) throw std::logic_error("fs mode without a feature size (setFeatureSize)");
}

std::array<float, 3> GlRaycaster::isoColour(const render::RenderParams& params) const {
  if (!tf_ || tf_->points.empty()) return {1, 1, 1};
  return tableColour(table_, normalizedDensity(params.isoValue, volume_.info().minValue, volume_.info().maxValue));
}

// The program of the frame's units; each unit's C++ part sets its uniforms and textures.
void GlRaycaster::bindUnits(const render::RenderParams& params, const render::FrameGeometry& g) {
  const std::vector<RaycastUnitUse> units =
      raycastUnits(params, atlas_->identityLayout() ? AtlasLayout::Identity : AtlasLayout::Paged);
  const ShaderRecipe recipe = raycastRecipe(units, params);
  const LinkedProgram& program = programs_.linked(raycastVertexRecipe(), recipe);
  glUseProgram(program.id);
  const RayBox box = rayBox(volume_.scan(), params, g);
  const RayBox occupied = occupiedBox(params, box);
  const RaycastTextures textures{tfTexture_, tf2dTexture_, preintTexture_, lhTexture_, sizeBinTexture_};
  const RaycastFrame frame{params, g, box, occupied, volume_, *atlas_, stats_.gradientMax, textures, aux_, isoColour(params)};
  UniformWriter writer(program, recipe);
  for (const auto& use : units)
    if (use.unit->bind) use.unit->bind(frame, writer);
  writer.checkComplete();
}

// The frame cleared to the background (what a ray with nothing on it composites to, and what
// the pixels the shader discards show), then one triangle over the viewport.
void GlRaycaster::drawFullscreenTriangle(const render::RenderParams& params, const render::FrameGeometry& g) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, g.width, g.height);
  const auto& bg = params.background;
  glClearColor(bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void GlRaycaster::draw(const render::RenderParams& params) {
  requireAuxVolume(params);
  updateAuxTexture(params);
  // The gradient atlas while precomputed gradients are asked for (whatever the mode, so that
  // switching modes does not upload the atlas again); a change refills the atlas.
  if (atlas_->setGradients(params.gradient == render::GradientOperator::Precomputed)) activeKey_.clear();
  updateActiveLeaves(params);
  if (params.preintegrated && render::supportsPreintegration(params.mode)) updatePreintegration(params);
  const render::FrameGeometry g = render::frameGeometry(volume_.scan(), params);
  resizeTarget(g.width, g.height);
  bindUnits(params, g);
  drawFullscreenTriangle(params, g);
}

Image GlRaycaster::render(const render::RenderParams& params) {
  draw(params);
  Image image;
  image.width = targetWidth_;
  image.height = targetHeight_;
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  std::vector<std::uint8_t> bottomUp(row * image.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(colour_, 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(bottomUp.size()), bottomUp.data());
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    char message[64];
    std::snprintf(message, sizeof(message), "GL error 0x%04x while rendering", error);
    throw std::runtime_error(message);
  }
  image.rgba.resize(bottomUp.size());
  for (int y = 0; y < image.height; ++y)
    std::copy_n(bottomUp.data() + (image.height - 1 - y) * row, row, image.rgba.data() + y * row);
  return image;
}

}  // namespace ctvdb::gpu
