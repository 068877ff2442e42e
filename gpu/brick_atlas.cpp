#include "gpu/brick_atlas.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sparse/block_table.h"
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
          const auto& e = table.at(gx >> 3, gy >> 3, gz >> 3);
          plane[ly * stride + lx] = sparse::BlockTable<TreeT>::voxel(e, int(gx & 7), int(gy & 7), int(gz & 7));
        }
      }
    }
  });
}

}  // namespace

BrickAtlas::BrickAtlas(const sparse::Volume& volume, int brickVoxels) : volume_(volume), brickVoxels_(brickVoxels) {
  if (brickVoxels < 8 || brickVoxels % 8 != 0) throw std::invalid_argument("brick size must be a multiple of 8 voxels");
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  if (slotStride() > max3d) throw std::invalid_argument("brick larger than GL_MAX_3D_TEXTURE_SIZE");
  const auto& dims = volume.scan().dims;
  for (int a = 0; a < 3; ++a) {
    leaves_[a] = static_cast<int>((dims[a] + 7) / 8);
    bricks_[a] = static_cast<int>((dims[a] + brickVoxels - 1) / brickVoxels);
  }
  const std::int64_t brickCount = std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2];
  slotOfBrick_.assign(brickCount, -1);
  active_.assign(brickCount, 0);
  pageTable_ = makeTexture3D(GL_RGBA8UI, bricks_[0], bricks_[1], bricks_[2], false);
  occupancy_ = makeTexture3D(GL_R8UI, leaves_[0], leaves_[1], leaves_[2], false);
}

BrickAtlas::~BrickAtlas() {
  const GLuint textures[3] = {atlas_, pageTable_, occupancy_};
  glDeleteTextures(3, textures);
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
  return {static_cast<int>(slot % slots_[0]), static_cast<int>((slot / slots_[0]) % slots_[1]),
          static_cast<int>(slot / (std::int64_t(slots_[0]) * slots_[1]))};
}

// A near-cubic grid of at least `wanted` slots within GL_MAX_3D_TEXTURE_SIZE. Drops what was resident.
void BrickAtlas::allocate(std::int64_t wanted) {
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  const int perAxis = std::min(255, max3d / slotStride());
  wanted = std::max<std::int64_t>(1, wanted);
  if (wanted > std::int64_t(perAxis) * perAxis * perAxis)
    throw std::runtime_error("the active bricks do not fit one atlas within GL_MAX_3D_TEXTURE_SIZE");
  int s = std::min(perAxis, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(wanted)))));
  slots_ = {s, s, 1};
  slots_[1] = static_cast<int>(std::min<std::int64_t>(perAxis, (wanted + s - 1) / s));
  if (std::int64_t(slots_[0]) * slots_[1] < wanted)
    slots_[2] = static_cast<int>((wanted + std::int64_t(slots_[0]) * slots_[1] - 1) / (std::int64_t(slots_[0]) * slots_[1]));
  capacity_ = std::int64_t(slots_[0]) * slots_[1] * slots_[2];
  if (atlas_) glDeleteTextures(1, &atlas_);
  const auto size = atlasSize();
  atlas_ = makeTexture3D(texelFormat(volume_.info().storage).internal, size[0], size[1], size[2], true);
  brickOfSlot_.assign(capacity_, -1);
  std::fill(slotOfBrick_.begin(), slotOfBrick_.end(), -1);
  stats_.atlasBytes = capacity_ * std::int64_t(slotStride()) * slotStride() * slotStride() *
                      texelFormat(volume_.info().storage).bytes;
}

void BrickAtlas::update(const std::vector<std::uint8_t>& activeLeaves) {
  if (activeLeaves.size() != static_cast<std::size_t>(leaves_[0]) * leaves_[1] * leaves_[2])
    throw std::invalid_argument("active leaves do not match the scan's leaf grid");
  const int lpb = brickVoxels_ / 8;
  std::fill(active_.begin(), active_.end(), 0);
  stats_.activeLeaves = 0;
  for (int z = 0; z < leaves_[2]; ++z)
    for (int y = 0; y < leaves_[1]; ++y)
      for (int x = 0; x < leaves_[0]; ++x) {
        if (!activeLeaves[(std::size_t(z) * leaves_[1] + y) * leaves_[0] + x]) continue;
        ++stats_.activeLeaves;
        active_[(std::size_t(z / lpb) * bricks_[1] + y / lpb) * bricks_[0] + x / lpb] = 1;
      }
  std::vector<std::int64_t> wanted;  // active and not resident
  stats_.activeBricks = 0;
  for (std::size_t b = 0; b < active_.size(); ++b) {
    if (!active_[b]) continue;
    ++stats_.activeBricks;
    if (slotOfBrick_[b] < 0) wanted.push_back(static_cast<std::int64_t>(b));
  }
  if (!atlas_) allocate(stats_.activeBricks);
  std::int64_t freeSlots = 0;
  for (auto b : brickOfSlot_) freeSlots += b < 0;
  if (std::int64_t(wanted.size()) > freeSlots) {
    // Evict the cached bricks no longer active; grow the atlas if that is not enough.
    std::int64_t evictable = 0;
    for (std::size_t b = 0; b < active_.size(); ++b) evictable += slotOfBrick_[b] >= 0 && !active_[b];
    if (std::int64_t(wanted.size()) <= freeSlots + evictable) {
      for (std::size_t b = 0; b < active_.size(); ++b)
        if (slotOfBrick_[b] >= 0 && !active_[b] && std::int64_t(wanted.size()) > freeSlots) {
          brickOfSlot_[slotOfBrick_[b]] = -1;
          slotOfBrick_[b] = -1;
          ++freeSlots;
        }
    } else {
      allocate(std::max<std::int64_t>(stats_.activeBricks, capacity_ + capacity_ / 2));
      wanted.clear();
      for (std::size_t b = 0; b < active_.size(); ++b)
        if (active_[b]) wanted.push_back(static_cast<std::int64_t>(b));
    }
  }
  // Fill and upload the new bricks, a batch at a time (bounded staging memory).
  const int stride = slotStride();
  const TexelFormat f = texelFormat(volume_.info().storage);
  const std::size_t perBrick = std::size_t(stride) * stride * stride * f.bytes;
  const std::size_t batch = std::max<std::size_t>(1, (std::size_t(256) << 20) / perBrick);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  std::int64_t nextFree = 0;
  sparse::visitGrid(volume_, [&](const auto& grid) {
    using TreeT = typename std::decay_t<decltype(grid)>::TreeType;
    const sparse::BlockTable<TreeT> table(grid.tree(), volume_.scan().dims);
    std::vector<std::uint8_t> staging;
    for (std::size_t first = 0; first < wanted.size(); first += batch) {
      const std::vector<std::int64_t> part(wanted.begin() + first,
                                           wanted.begin() + std::min(wanted.size(), first + batch));
      fillBricks(table, part, bricks_, brickVoxels_, stride, staging);
      for (std::size_t n = 0; n < part.size(); ++n) {
        while (brickOfSlot_[nextFree] >= 0) ++nextFree;
        brickOfSlot_[nextFree] = part[n];
        slotOfBrick_[part[n]] = nextFree;
        const auto s = slotCoords(nextFree);
        glTextureSubImage3D(atlas_, 0, s[0] * stride, s[1] * stride, s[2] * stride, stride, stride, stride, f.format,
                            f.type, staging.data() + n * perBrick);
      }
    }
  });
  stats_.uploadedBricks = static_cast<std::int64_t>(wanted.size());
  // The page table maps every resident brick (cached ones hold real voxels too).
  std::vector<std::uint8_t> page(active_.size() * 4, 0);
  stats_.residentBricks = 0;
  for (std::size_t b = 0; b < active_.size(); ++b) {
    if (slotOfBrick_[b] < 0) continue;
    ++stats_.residentBricks;
    const auto s = slotCoords(slotOfBrick_[b]);
    page[b * 4 + 0] = static_cast<std::uint8_t>(s[0]);
    page[b * 4 + 1] = static_cast<std::uint8_t>(s[1]);
    page[b * 4 + 2] = static_cast<std::uint8_t>(s[2]);
    page[b * 4 + 3] = 1;
  }
  glTextureSubImage3D(pageTable_, 0, 0, 0, 0, bricks_[0], bricks_[1], bricks_[2], GL_RGBA_INTEGER, GL_UNSIGNED_BYTE,
                      page.data());
  glTextureSubImage3D(occupancy_, 0, 0, 0, 0, leaves_[0], leaves_[1], leaves_[2], GL_RED_INTEGER, GL_UNSIGNED_BYTE,
                      activeLeaves.data());
  stats_.activeVoxelBytes = stats_.activeLeaves * 512 * f.bytes;
}

}  // namespace ctvdb::gpu
