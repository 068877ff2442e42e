#include "gpu/brick_atlas.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "gpu/draw_lock.h"
#include "gpu/leaf_distance.h"
#include "gpu/leaf_size.h"
#include "render/frame_geometry.h"
#include "sparse/block_table.h"
#include "sparse/lod_level.h"
#include "sparse/volume_grid.h"

namespace ctvdb::gpu {
namespace {

struct TexelFormat {
  GLenum internal, format, type;
  int bytes;
};

TexelFormat texelFormat(sparse::StorageType s) {
  switch (s) {
    case sparse::StorageType::UInt8: return {GL_R8, GL_RED, GL_UNSIGNED_BYTE, 1};
    case sparse::StorageType::UInt16: return {GL_R16, GL_RED, GL_UNSIGNED_SHORT, 2};
    case sparse::StorageType::Float: return {GL_R32F, GL_RED, GL_FLOAT, 4};
  }
  throw std::logic_error("unknown storage type");
}

GLuint makeTexture3D(GLenum internal, int x, int y, int z, bool linear) {
  GLuint tex = 0;
  glCreateTextures(GL_TEXTURE_3D, 1, &tex);
  glTextureStorage3D(tex, 1, internal, x, y, z);
  const GLint filter = linear ? GL_LINEAR : GL_NEAREST;
  glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, filter);
  glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, filter);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(tex, wrap, GL_CLAMP_TO_EDGE);
  return tex;
}

// Fills `count` bricks (stride^3 texels each, X fastest) from the scan, apron included.
template <typename TreeT>
void fillBricks(const sparse::BlockTable<TreeT>& table, const std::vector<std::int64_t>& bricks,
                const std::array<int, 3>& brickGrid, int brickVoxels, int stride, std::vector<std::uint8_t>& out) {
  using ValueT = typename TreeT::ValueType;
  static_assert(TreeT::LeafNodeType::LOG2DIM == kLeafLog2, "the scan's leaves are the 8^3 of gpu/leaf_size.h");
  const auto& dims = table.dims();
  const std::size_t perBrick = static_cast<std::size_t>(stride) * stride * stride;
  out.resize(bricks.size() * perBrick * sizeof(ValueT));
  auto* dst = reinterpret_cast<ValueT*>(out.data());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bricks.size() * stride), [&](const auto& r) {
    for (std::size_t job = r.begin(); job != r.end(); ++job) {
      const std::size_t n = job / stride;
      const int lz = static_cast<int>(job % stride);
      const std::int64_t b = bricks[n];
      const std::int64_t base[3] = {(b % brickGrid[0]) * brickVoxels - BrickAtlas::kApron,
                                    ((b / brickGrid[0]) % brickGrid[1]) * brickVoxels - BrickAtlas::kApron,
                                    (b / (std::int64_t(brickGrid[0]) * brickGrid[1])) * brickVoxels - BrickAtlas::kApron};
      const std::int64_t gz = std::clamp<std::int64_t>(base[2] + lz, 0, dims[2] - 1);
      ValueT* plane = dst + n * perBrick + static_cast<std::size_t>(lz) * stride * stride;
      for (int ly = 0; ly < stride; ++ly) {
        const std::int64_t gy = std::clamp<std::int64_t>(base[1] + ly, 0, dims[1] - 1);
        for (int lx = 0; lx < stride; ++lx) {
          const std::int64_t gx = std::clamp<std::int64_t>(base[0] + lx, 0, dims[0] - 1);
          const auto& e = table.at(gx >> kLeafLog2, gy >> kLeafLog2, gz >> kLeafLog2);
          plane[ly * stride + lx] =
              sparse::BlockTable<TreeT>::voxel(e, int(gx & kLeafMask), int(gy & kLeafMask), int(gz & kLeafMask));
        }
      }
    }
  });
}

// The precomputed gradients of `count` filled bricks (stride^3 texels each): RGBA per texel, the
// differences of the GL-normalized values either side along x, y and z times `perScanVoxel`
// (1 / 2^level), clamped to the slot at its outer texels (which no sample's footprint reaches).
template <typename ValueT>
void brickGradients(const ValueT* bricks, std::size_t count, int stride, double normalize, double perScanVoxel,
                    std::vector<float>& out) {
  const std::size_t perBrick = std::size_t(stride) * stride * stride;
  out.resize(count * perBrick * 4);
  const float k = static_cast<float>(perScanVoxel / normalize);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count * stride), [&](const auto& r) {
    for (std::size_t job = r.begin(); job != r.end(); ++job) {
      const std::size_t n = job / stride;
      const int z = static_cast<int>(job % stride);
      const ValueT* v = bricks + n * perBrick;
      float* g = out.data() + (n * perBrick + std::size_t(z) * stride * stride) * 4;
      auto at = [&](int x, int y, int zz) {
        return static_cast<float>(v[(std::size_t(zz) * stride + y) * stride + x]);
      };
      const int zm = std::max(z - 1, 0), zp = std::min(z + 1, stride - 1);
      for (int y = 0; y < stride; ++y) {
        const int ym = std::max(y - 1, 0), yp = std::min(y + 1, stride - 1);
        for (int x = 0; x < stride; ++x, g += 4) {
          const int xm = std::max(x - 1, 0), xp = std::min(x + 1, stride - 1);
          g[0] = (at(xp, y, z) - at(xm, y, z)) * k;
          g[1] = (at(x, yp, z) - at(x, ym, z)) * k;
          g[2] = (at(x, y, zp) - at(x, y, zm)) * k;
          g[3] = 0.0f;
        }
      }
    }
  });
}

// The GL normalization of stored values: R8 and R16 read as value / max, R32F as the value.
double glNormalization(sparse::StorageType s) {
  switch (s) {
    case sparse::StorageType::UInt8: return 255.0;
    case sparse::StorageType::UInt16: return 65535.0;
    case sparse::StorageType::Float: return 1.0;
  }
  return 1.0;
}

constexpr int kGradientTexelBytes = 8;  // RGBA16F

}  // namespace

int BrickAtlasStats::finestLevel() const {
  for (std::size_t l = 0; l < bricksAtLevel.size(); ++l)
    if (bricksAtLevel[l] > 0) return static_cast<int>(l);
  return -1;
}

int BrickAtlasStats::coarsestLevel() const {
  for (std::size_t l = bricksAtLevel.size(); l-- > 0;)
    if (bricksAtLevel[l] > 0) return static_cast<int>(l);
  return -1;
}

BrickAtlas::BrickAtlas(const sparse::Volume& volume, int brickVoxels) : volume_(volume), brickVoxels_(brickVoxels) {
  if (brickVoxels < kLeafVoxels || brickVoxels % kLeafVoxels != 0) throw std::invalid_argument("brick size must be a multiple of 8 voxels");
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  if (slotStride() > max3d) throw std::invalid_argument("brick larger than GL_MAX_3D_TEXTURE_SIZE");
  levels_.push_back(volume);
  const auto& dims = volume.scan().dims;
  for (int a = 0; a < 3; ++a) {
    leaves_[a] = static_cast<int>(leavesFor(dims[a]));
    bricks_[a] = static_cast<int>((dims[a] + brickVoxels - 1) / brickVoxels);
  }
  const std::int64_t brickCount = std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2];
  // Keys: every brick of every level down to the level of one brick.
  std::int64_t next = 0;
  for (int l = 0;; ++l) {
    keyOffset_.push_back(next);
    const auto b = levelBricks(l);
    next += b[0] * b[1] * b[2];
    if (b[0] == 1 && b[1] == 1 && b[2] == 1) break;
  }
  keyOffset_.push_back(next);
  slotKeys_.reset(0, next);
  active_.assign(brickCount, 0);
  levelOfBrick_.assign(brickCount, -1);
  pageTable_ = makeTexture3D(GL_RGBA8UI, bricks_[0], bricks_[1], bricks_[2], false);
  occupancy_ = makeTexture3D(GL_R8UI, leaves_[0], leaves_[1], leaves_[2], false);
  stats_.slotBytes = std::int64_t(slotStride()) * slotStride() * slotStride() * texelFormat(volume.info().storage).bytes;
}

BrickAtlas::~BrickAtlas() {
  const GLuint textures[4] = {atlas_, pageTable_, occupancy_, gradientAtlas_};
  glDeleteTextures(4, textures);
}

void BrickAtlas::dropTextures() {
  const GLuint textures[2] = {atlas_, gradientAtlas_};
  glDeleteTextures(2, textures);
  atlas_ = gradientAtlas_ = 0;
}

bool BrickAtlas::setGradients(bool on) {
  if (on == gradients_) return false;
  gradients_ = on;
  const std::int64_t texels = std::int64_t(slotStride()) * slotStride() * slotStride();
  stats_.slotBytes = texels * (texelFormat(volume_.info().storage).bytes + (on ? kGradientTexelBytes : 0));
  dropTextures();
  return true;
}

double BrickAtlas::gradientTexelScale() const {
  if (volume_.info().storage != sparse::StorageType::Float) return 1.0;
  return std::max(1.0, 2.0 * std::max(std::abs(volume_.info().minValue), std::abs(volume_.info().maxValue)));
}

std::array<int, 3> BrickAtlas::atlasSize() const {
  return {slots_[0] * slotStride(), slots_[1] * slotStride(), slots_[2] * slotStride()};
}

double BrickAtlas::texelScale() const {
  switch (volume_.info().storage) {
    case sparse::StorageType::UInt8: return 255.0;
    case sparse::StorageType::UInt16: return 65535.0;
    case sparse::StorageType::Float: return 1.0;
  }
  return 1.0;
}

std::array<int, 3> BrickAtlas::slotCoords(std::int64_t slot) const {
  assert(slot >= 0 && slot < slotKeys_.capacity());
  return {static_cast<int>(slot % slots_[0]), static_cast<int>((slot / slots_[0]) % slots_[1]),
          static_cast<int>(slot / (std::int64_t(slots_[0]) * slots_[1]))};
}

std::array<std::int64_t, 3> BrickAtlas::levelBricks(int l) const {
  const auto d = sparse::lodDims(volume_.scan().dims, l);
  return {(d[0] + brickVoxels_ - 1) / brickVoxels_, (d[1] + brickVoxels_ - 1) / brickVoxels_,
          (d[2] + brickVoxels_ - 1) / brickVoxels_};
}

std::int64_t BrickAtlas::coarseBrick(int l, std::int64_t b) const {
  assert(b >= 0 && b < std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2] && l >= 0 && l + 1 < int(keyOffset_.size()));
  const std::int64_t bx = b % bricks_[0], by = (b / bricks_[0]) % bricks_[1], bz = b / (std::int64_t(bricks_[0]) * bricks_[1]);
  const auto n = levelBricks(l);
  return ((bz >> l) * n[1] + (by >> l)) * n[0] + (bx >> l);
}

std::int64_t BrickAtlas::key(int l, std::int64_t coarse) const {
  assert(l >= 0 && l + 1 < int(keyOffset_.size()) && coarse >= 0 && keyOffset_[l] + coarse < keyOffset_[l + 1]);
  return keyOffset_[l] + coarse;
}

void BrickAtlas::setBudget(std::int64_t bytes) { budget_ = std::max<std::int64_t>(0, bytes); }

void BrickAtlas::setLevels(std::vector<sparse::Volume> coarser) {
  levels_.resize(1);
  for (auto& v : coarser) {
    if (v.scan().dims != sparse::lodDims(volume_.scan().dims, levelsBuilt()) || v.info().storage != volume_.info().storage)
      throw std::invalid_argument("a level of detail does not match the scan");
    levels_.push_back(std::move(v));
  }
}

const sparse::Volume& BrickAtlas::level(int l) {
  while (levelsBuilt() <= l) levels_.push_back(sparse::buildLodLevel(levels_.back()));
  return levels_[l];
}

namespace {
int slotsPerAxis(int stride) {
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  return std::max(1, std::min(255, max3d / stride));
}
}  // namespace

std::int64_t BrickAtlas::maxSlots() const {
  const std::int64_t perAxis = slotsPerAxis(slotStride());
  std::int64_t cap = perAxis * perAxis * perAxis;
  if (budget_ > 0) cap = std::min(cap, std::max<std::int64_t>(1, budget_ / stats_.slotBytes));
  // The largest near-cubic grid within cap.
  const auto g = slotGrid(-cap);
  return std::int64_t(g[0]) * g[1] * g[2];
}

// wanted > 0: a near-cubic grid of at least `wanted` slots (within the GL limit); wanted < 0: the
// largest near-cubic grid of at most -wanted slots.
std::array<int, 3> BrickAtlas::slotGrid(std::int64_t wanted) const {
  const int perAxis = slotsPerAxis(slotStride());
  if (wanted < 0) {
    const std::int64_t cap = -wanted;
    const int s0 = std::clamp(static_cast<int>(std::floor(std::cbrt(double(cap)) + 1e-9)), 1, perAxis);
    const int s1 = std::clamp(static_cast<int>(std::floor(std::sqrt(double(cap / s0)) + 1e-9)), 1, perAxis);
    const int s2 = static_cast<int>(std::clamp<std::int64_t>(cap / (std::int64_t(s0) * s1), 1, perAxis));
    return {s0, s1, s2};
  }
  wanted = std::max<std::int64_t>(1, wanted);
  if (wanted > std::int64_t(perAxis) * perAxis * perAxis)
    throw std::runtime_error("the active bricks do not fit one atlas within GL_MAX_3D_TEXTURE_SIZE");
  const int s = std::min(perAxis, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(wanted)))));
  std::array<int, 3> g{s, static_cast<int>(std::min<std::int64_t>(perAxis, (wanted + s - 1) / s)), 1};
  if (std::int64_t(g[0]) * g[1] < wanted)
    g[2] = static_cast<int>((wanted + std::int64_t(g[0]) * g[1] - 1) / (std::int64_t(g[0]) * g[1]));
  return g;
}

// An atlas of at least `wanted` slots, at most maxSlots(). Drops what was resident.
void BrickAtlas::allocate(std::int64_t wanted) {
  const std::int64_t cap = maxSlots();
  auto g = slotGrid(std::min(std::max<std::int64_t>(1, wanted), cap));
  if (std::int64_t(g[0]) * g[1] * g[2] > cap) g = slotGrid(-cap);
  slots_ = g;
  const std::int64_t capacity = std::int64_t(slots_[0]) * slots_[1] * slots_[2];
  dropTextures();
  const auto size = atlasSize();
  atlas_ = makeTexture3D(texelFormat(volume_.info().storage).internal, size[0], size[1], size[2], true);
  if (gradients_) gradientAtlas_ = makeTexture3D(GL_RGBA16F, size[0], size[1], size[2], true);
  slotKeys_.reset(capacity, keyOffset_.back());
  stats_.atlasBytes = capacity * stats_.slotBytes;
}

bool BrickAtlas::identityFits() const {
  const std::int64_t all = std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2];
  const int perAxis = slotsPerAxis(slotStride());
  return identityAllowed_ && bricks_[0] <= perAxis && bricks_[1] <= perAxis && bricks_[2] <= perAxis && all <= maxSlots() &&
         all * stats_.slotBytes <= kIdentityMaxBytes;
}

// The slot grid is the brick grid; brick b (level 0, key b) goes to slot b: uploadBricks places
// keys in order into the first free slot.
void BrickAtlas::allocateIdentity() {
  const std::int64_t all = std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2];
  dropTextures();
  slots_ = bricks_;
  const auto size = atlasSize();
  atlas_ = makeTexture3D(texelFormat(volume_.info().storage).internal, size[0], size[1], size[2], true);
  if (gradients_) gradientAtlas_ = makeTexture3D(GL_RGBA16F, size[0], size[1], size[2], true);
  slotKeys_.reset(all, keyOffset_.back());
  stats_.atlasBytes = all * stats_.slotBytes;
  std::vector<std::int64_t> keys(static_cast<std::size_t>(all));
  std::iota(keys.begin(), keys.end(), keyOffset_[0]);
  uploadBricks(keys);
  for (std::int64_t b = 0; b < all; ++b) assert(slotKeys_.slotOf(key(0, b)) == b);
}

// Per active brick its level: the finest level whose bricks fit maxSlots(), then the nearest of
// those refined one level while the slots last.
void BrickAtlas::chooseLevels(const std::vector<std::int64_t>& activeList, const std::array<double, 3>* eye) {
  std::fill(levelOfBrick_.begin(), levelOfBrick_.end(), std::int8_t(-1));
  const std::int64_t limit = maxSlots();
  const int coarsest = static_cast<int>(keyOffset_.size()) - 2;
  const auto groupsAt = [&](int l) {
    std::vector<std::int64_t> g;
    g.reserve(activeList.size());
    for (auto b : activeList) g.push_back(coarseBrick(l, b));
    std::sort(g.begin(), g.end());
    g.erase(std::unique(g.begin(), g.end()), g.end());
    return g;
  };
  int L = 0;
  std::vector<std::int64_t> groups = groupsAt(0);
  while (std::int64_t(groups.size()) > limit && L < coarsest) groups = groupsAt(++L);
  for (auto b : activeList) levelOfBrick_[b] = static_cast<std::int8_t>(L);
  if (L == 0) return;
  // Refinement: level-L bricks nearest the eye first (ties: by index), each costing its active
  // level-(L-1) bricks less the one slot it frees.
  const auto n = levelBricks(L);
  const double side = double(brickVoxels_) * double(std::int64_t(1) << L);
  std::vector<std::pair<double, std::int64_t>> order;
  for (auto g : groups) {
    double d = double(g);
    if (eye) {
      const double c[3] = {(double(g % n[0]) + 0.5) * side, (double((g / n[0]) % n[1]) + 0.5) * side,
                           (double(g / (n[0] * n[1])) + 0.5) * side};
      d = std::hypot(c[0] - (*eye)[0], c[1] - (*eye)[1], c[2] - (*eye)[2]);
    }
    order.emplace_back(d, g);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::vector<std::int64_t>> members(groups.size());  // active bricks per group
  std::vector<std::int64_t> finer(groups.size());                 // their distinct level-(L-1) bricks
  for (auto b : activeList) {
    const auto it = std::lower_bound(groups.begin(), groups.end(), coarseBrick(L, b));
    members[it - groups.begin()].push_back(b);
  }
  std::int64_t used = static_cast<std::int64_t>(groups.size());
  for (const auto& [d, g] : order) {
    const std::size_t gi = std::lower_bound(groups.begin(), groups.end(), g) - groups.begin();
    std::vector<std::int64_t> f;
    for (auto b : members[gi]) f.push_back(coarseBrick(L - 1, b));
    std::sort(f.begin(), f.end());
    const std::int64_t cost = std::int64_t(std::unique(f.begin(), f.end()) - f.begin()) - 1;
    if (used + cost > limit) continue;
    used += cost;
    for (auto b : members[gi]) levelOfBrick_[b] = static_cast<std::int8_t>(L - 1);
  }
}

std::vector<std::uint8_t> BrickAtlas::bricksInView(const render::Frustum& view) const {
  std::vector<std::uint8_t> in(static_cast<std::size_t>(bricks_[0]) * bricks_[1] * bricks_[2], 0);
  const double b = brickVoxels_, m = kApron;
  for (int z = 0; z < bricks_[2]; ++z)
    for (int y = 0; y < bricks_[1]; ++y)
      for (int x = 0; x < bricks_[0]; ++x) {
        const render::Vec3 lo{x * b - m, y * b - m, z * b - m}, hi{(x + 1) * b + m, (y + 1) * b + m, (z + 1) * b + m};
        in[(std::size_t(z) * bricks_[1] + y) * bricks_[0] + x] = view.outside(lo, hi) ? 0 : 1;
      }
  return in;
}

void BrickAtlas::update(const std::vector<std::uint8_t>& activeLeaves, const std::array<double, 3>* eye,
                        const render::Frustum* view) {
  if (activeLeaves.size() != static_cast<std::size_t>(leaves_[0]) * leaves_[1] * leaves_[2])
    throw std::invalid_argument("active leaves do not match the scan's leaf grid");
  const std::vector<std::int64_t> activeList = markActiveBricks(activeLeaves, view);
  stats_.budgetBytes = budget_;
  if (atlas_ && slotKeys_.capacity() > maxSlots()) dropTextures();  // a smaller budget than the atlas holds
  const bool identity = identityFits();
  if (atlas_ && identity != identity_) dropTextures();
  identity_ = identity;
  chooseLevels(activeList, eye);  // every active brick at level 0 in the identity layout
  std::vector<char> wanted;
  const std::vector<std::int64_t> keys = shownKeys(activeList, &wanted);
  std::int64_t uploaded = 0;
  if (!atlas_ && identity_) {
    allocateIdentity();
    uploaded = slotKeys_.capacity();
  }
  // Room for every active brick, culled ones included, where the budget allows: orbiting then
  // uploads each brick once and evicts none (culling saves the budget only when it is tight).
  if (!atlas_) allocate(std::max<std::int64_t>(static_cast<std::int64_t>(keys.size()), stats_.activeBricks + stats_.culledBricks));
  const std::vector<std::int64_t> missing = makeRoom(keys, wanted);
  assert(!identity_ || missing.empty());
  uploadBricks(missing);
  stats_.uploadedBricks = uploaded + static_cast<std::int64_t>(missing.size());
  writePageTable();
  // Per leaf 0 where active, else its distance to the nearest active leaf (gpu/leaf_distance.h);
  // again only when the active leaves changed (an update for the view alone keeps them).
  if (activeLeaves != occupancyOf_) {
    const std::vector<std::uint8_t> distance = chessboardLeafDistance(activeLeaves, leaves_);
    glTextureSubImage3D(occupancy_, 0, 0, 0, 0, leaves_[0], leaves_[1], leaves_[2], GL_RED_INTEGER, GL_UNSIGNED_BYTE,
                        distance.data());
    occupancyOf_ = activeLeaves;
  }
  stats_.activeVoxelBytes = stats_.activeLeaves * kLeafVoxelCount * texelFormat(volume_.info().storage).bytes;
}

// Per brick, active where it holds an active leaf and (with a view) is not wholly outside it;
// the list of the active bricks, in brick order.
std::vector<std::int64_t> BrickAtlas::markActiveBricks(const std::vector<std::uint8_t>& activeLeaves,
                                                       const render::Frustum* view) {
  const int lpb = brickVoxels_ / kLeafVoxels;
  std::fill(active_.begin(), active_.end(), 0);
  stats_.activeLeaves = 0;
  for (int z = 0; z < leaves_[2]; ++z)
    for (int y = 0; y < leaves_[1]; ++y)
      for (int x = 0; x < leaves_[0]; ++x) {
        if (!activeLeaves[(std::size_t(z) * leaves_[1] + y) * leaves_[0] + x]) continue;
        ++stats_.activeLeaves;
        active_[(std::size_t(z / lpb) * bricks_[1] + y / lpb) * bricks_[0] + x / lpb] = 1;
      }
  stats_.culledBricks = 0;
  if (view) {
    const std::vector<std::uint8_t> in = bricksInView(*view);
    for (std::size_t b = 0; b < active_.size(); ++b)
      if (active_[b] && !in[b]) {
        active_[b] = 0;
        ++stats_.culledBricks;
      }
  }
  std::vector<std::int64_t> activeList;
  for (std::size_t b = 0; b < active_.size(); ++b)
    if (active_[b]) activeList.push_back(static_cast<std::int64_t>(b));
  stats_.activeBricks = static_cast<std::int64_t>(activeList.size());
  return activeList;
}

// The keys the active bricks are shown by (each brick's at its level), sorted; wanted: per key.
std::vector<std::int64_t> BrickAtlas::shownKeys(const std::vector<std::int64_t>& activeList, std::vector<char>* wanted) const {
  wanted->assign(static_cast<std::size_t>(keyOffset_.back()), 0);
  std::vector<std::int64_t> keys;
  for (auto b : activeList) {
    const std::int64_t k = key(levelOfBrick_[b], coarseBrick(levelOfBrick_[b], b));
    if (!(*wanted)[k]) keys.push_back(k);
    (*wanted)[k] = 1;
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// The keys to upload: those not resident, after evicting cached bricks no longer shown; where
// that is not enough the atlas grows (within the budget) and every key is uploaded afresh.
std::vector<std::int64_t> BrickAtlas::makeRoom(const std::vector<std::int64_t>& keys, const std::vector<char>& wanted) {
  std::vector<std::int64_t> missing = slotKeys_.missing(keys);
  if (slotKeys_.makeRoom(static_cast<std::int64_t>(missing.size()), wanted)) return missing;
  const std::int64_t capacity = slotKeys_.capacity();
  allocate(std::max<std::int64_t>(static_cast<std::int64_t>(keys.size()), capacity + capacity / 2));
  return keys;
}

// Fills and uploads the missing bricks, level by level, a batch of 32 MB at a time (bounded staging
// memory), giving the viewer's UI its turn at GL between bricks when it waits (gpu/draw_lock.h).
void BrickAtlas::uploadBricks(const std::vector<std::int64_t>& missing) {
  const int stride = slotStride();
  const TexelFormat f = texelFormat(volume_.info().storage);
  const std::size_t perBrick = std::size_t(stride) * stride * stride * f.bytes;
  // About 32 MB of staging a batch, the gradients' floats (RGBA a texel) included.
  const std::size_t gradientBrick = std::size_t(stride) * stride * stride * 4;
  const std::size_t stagedBrick = perBrick + (gradients_ ? gradientBrick * sizeof(float) : 0);
  const std::size_t batch = std::max<std::size_t>(1, (std::size_t(32) << 20) / stagedBrick);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  std::int64_t nextFree = 0;
  for (int l = 0; l + 1 < static_cast<int>(keyOffset_.size()); ++l) {
    std::vector<std::int64_t> bricks;  // level-l brick indices to upload
    for (auto k : missing)
      if (k >= keyOffset_[l] && k < keyOffset_[l + 1]) bricks.push_back(k - keyOffset_[l]);
    if (bricks.empty()) continue;
    const auto nb = levelBricks(l);
    const std::array<int, 3> grid{int(nb[0]), int(nb[1]), int(nb[2])};
    const sparse::Volume& lv = level(l);
    sparse::visitGrid(lv, [&](const auto& g) {
      using TreeT = typename std::decay_t<decltype(g)>::TreeType;
      const sparse::BlockTable<TreeT> table(g.tree(), lv.scan().dims);
      using ValueT = typename TreeT::ValueType;
      std::vector<std::uint8_t> staging;
      std::vector<float> gradients;
      for (std::size_t first = 0; first < bricks.size(); first += batch) {
        const std::vector<std::int64_t> part(bricks.begin() + first,
                                             bricks.begin() + std::min(bricks.size(), first + batch));
        fillBricks(table, part, grid, brickVoxels_, stride, staging);
        if (gradients_)
          brickGradients(reinterpret_cast<const ValueT*>(staging.data()), part.size(), stride,
                         glNormalization(volume_.info().storage) * gradientTexelScale(), 1.0 / double(1 << l),
                         gradients);
        for (std::size_t n = 0; n < part.size(); ++n) {
          const auto s = slotCoords(slotKeys_.place(key(l, part[n]), &nextFree));
          glTextureSubImage3D(atlas_, 0, s[0] * stride, s[1] * stride, s[2] * stride, stride, stride, stride, f.format,
                              f.type, staging.data() + n * perBrick);
          if (gradients_)
            glTextureSubImage3D(gradientAtlas_, 0, s[0] * stride, s[1] * stride, s[2] * stride, stride, stride, stride,
                                GL_RGBA, GL_FLOAT, gradients.data() + n * gradientBrick);
          drawLock().yieldIfWaiting();  // the viewer's UI between bricks
        }
      }
    });
  }
}

// The page table: an active brick maps to the slot of the level it is shown at; an inactive one
// to its own (level 0) slot when that is still cached (cached bricks hold real voxels too).
void BrickAtlas::writePageTable() {
  std::vector<std::uint8_t> page(active_.size() * 4, 0);
  stats_.residentBricks = slotKeys_.residentKeys();
  stats_.bricksAtLevel.assign(keyOffset_.size() - 1, 0);
  for (std::size_t b = 0; b < active_.size(); ++b) {
    const int l = levelOfBrick_[b] >= 0 ? levelOfBrick_[b] : 0;
    const std::int64_t slot = slotKeys_.slotOf(key(l, coarseBrick(l, static_cast<std::int64_t>(b))));
    if (slot < 0) continue;
    if (levelOfBrick_[b] >= 0) ++stats_.bricksAtLevel[l];
    const auto s = slotCoords(slot);
    page[b * 4 + 0] = static_cast<std::uint8_t>(s[0]);
    page[b * 4 + 1] = static_cast<std::uint8_t>(s[1]);
    page[b * 4 + 2] = static_cast<std::uint8_t>(s[2]);
    page[b * 4 + 3] = static_cast<std::uint8_t>(1 + l);
  }
  glTextureSubImage3D(pageTable_, 0, 0, 0, 0, bricks_[0], bricks_[1], bricks_[2], GL_RGBA_INTEGER, GL_UNSIGNED_BYTE,
                      page.data());
}

}  // namespace ctvdb::gpu
