#include "sparse/outside_distance.h"

#include <nanoflann.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sparse/leaf_layout.h"

namespace ctvdb::sparse {
namespace {

enum BlockKind : std::uint8_t { kNoOutside = 0, kAllOutside = 1, kSomeOutside = 2 };

// Which blocks hold outside air.
std::vector<std::uint8_t> outsideBlocks(const FeatureSize& fs, const std::vector<std::uint8_t>& outsideRegion) {
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  const std::int64_t n = nb[0] * nb[1] * nb[2];
  std::vector<std::uint8_t> kind(static_cast<std::size_t>(n), kNoOutside);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 256), [&](const auto& r) {
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      if (fs.blockIsUniform(b)) {
        kind[b] = outsideRegion[fs.regionOfBlock(b)] ? kAllOutside : kNoOutside;
        continue;
      }
      const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
      for (std::int64_t x = bx * 8; x < std::min(dims[0], bx * 8 + 8) && !kind[b]; ++x)
        for (std::int64_t y = by * 8; y < std::min(dims[1], by * 8 + 8) && !kind[b]; ++y)
          for (std::int64_t z = bz * 8; z < std::min(dims[2], bz * 8 + 8); ++z)
            if (outsideRegion[fs.regionOf(x, y, z)]) {
              kind[b] = kSomeOutside;
              break;
            }
    }
  });
  return kind;
}

// The blocks of outside air on its surface: some outside voxels, or all with a face neighbour in
// the scan that is not all outside. In block order.
std::vector<std::int64_t> surfaceBlockList(const std::vector<std::uint8_t>& kind, const std::array<std::int64_t, 3>& nb) {
  std::vector<std::vector<std::int64_t>> layers(static_cast<std::size_t>(nb[2]));
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb[2]), [&](const auto& r) {
    for (std::int64_t bz = r.begin(); bz != r.end(); ++bz)
      for (std::int64_t by = 0; by < nb[1]; ++by)
        for (std::int64_t bx = 0; bx < nb[0]; ++bx) {
          const std::int64_t b = (bz * nb[1] + by) * nb[0] + bx;
          if (kind[b] == kNoOutside) continue;
          bool surface = kind[b] == kSomeOutside;
          const std::int64_t q[3] = {bx, by, bz}, stride[3] = {1, nb[0], nb[0] * nb[1]};
          for (int a = 0; a < 3 && !surface; ++a)
            for (int s = -1; s <= 1 && !surface; s += 2)
              if (q[a] + s >= 0 && q[a] + s < nb[a]) surface = kind[b + s * stride[a]] != kAllOutside;
          if (surface) layers[bz].push_back(b);
        }
  });
  std::vector<std::int64_t> out;
  for (const auto& l : layers) out.insert(out.end(), l.begin(), l.end());
  return out;
}

// The surface blocks' centres (of their voxel centres' boxes), world units, for nanoflann.
struct Centres {
  std::vector<std::array<double, 3>> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t axis) const { return points[i][axis]; }
  template <typename Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using CentreTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Centres>, Centres, 3, std::uint32_t>;

}  // namespace

struct OutsideDistance::Impl {
  const FeatureSize& fs;
  const std::vector<std::uint8_t>& outsideRegion;
  std::array<double, 3> spacing;
  std::vector<std::uint8_t> kind;
  std::vector<std::int64_t> surface;
  // Per surface block with some outside voxels: which (bit leafOffset(x, y, z) of the voxel at
  // (x, y, z) from the block's origin); all zero for the others.
  std::vector<std::array<std::uint64_t, 8>> outsideVoxels;
  Centres centres;
  double halfDiagonal = 0;  // world units, a little over the largest block's, so no rounding prunes a nearer block
  std::unique_ptr<CentreTree> tree;

  Impl(const FeatureSize& f, const std::vector<std::uint8_t>& outside, const std::array<double, 3>& sp)
      : fs(f), outsideRegion(outside), spacing(sp), kind(outsideBlocks(f, outside)), surface(surfaceBlockList(kind, f.blocks())) {
    centres.points.resize(surface.size());
    outsideVoxels.resize(surface.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surface.size(), 1024), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const auto [lo, hi] = voxelBox(surface[i]);
        for (int a = 0; a < 3; ++a) centres.points[i][a] = 0.5 * double(lo[a] + hi[a]) * spacing[a];
        if (kind[surface[i]] != kSomeOutside) continue;
        auto& bits = outsideVoxels[i];  // zero from the resize
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
          for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
            for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
              if (outsideRegion[fs.regionOf(x, y, z)]) {
                const int k = leafOffset(int(x - lo[0]), int(y - lo[1]), int(z - lo[2]));
                bits[k >> 6] |= std::uint64_t(1) << (k & 63);
              }
      }
    });
    halfDiagonal = 3.5 * std::sqrt(sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2]) * (1.0 + 1e-9);
    if (!surface.empty()) tree = std::make_unique<CentreTree>(3, centres, nanoflann::KDTreeSingleIndexAdaptorParams(8));
  }

  // Block b's first and last voxel, clipped to the scan.
  std::array<std::array<std::int64_t, 3>, 2> voxelBox(std::int64_t b) const {
    const auto& nb = fs.blocks();
    const auto& dims = fs.dims();
    const std::int64_t q[3] = {b % nb[0], (b / nb[0]) % nb[1], b / (nb[0] * nb[1])};
    std::array<std::array<std::int64_t, 3>, 2> box;
    for (int a = 0; a < 3; ++a) {
      box[0][a] = q[a] * 8;
      box[1][a] = std::min(dims[a], box[0][a] + 8) - 1;
    }
    return box;
  }

  double dist2(const std::array<double, 3>& c, double x, double y, double z) const {
    const double dx = (x - c[0]) * spacing[0], dy = (y - c[1]) * spacing[1], dz = (z - c[2]) * spacing[2];
    return dx * dx + dy * dy + dz * dz;
  }

  // Lowers best2 to the squared distance from c to the nearest outside voxel of block b, if nearer;
  // i: b's place among the surface blocks (read where b holds some outside voxels: every such
  // block is one).
  void measureBlock(std::int64_t b, std::size_t i, const std::array<double, 3>& c, double& best2) const {
    const auto [lo, hi] = voxelBox(b);
    // The nearest point of the box of the block's voxel centres: no voxel of it is nearer.
    const double p[3] = {std::clamp(c[0], double(lo[0]), double(hi[0])), std::clamp(c[1], double(lo[1]), double(hi[1])),
                         std::clamp(c[2], double(lo[2]), double(hi[2]))};
    if (kind[b] == kAllOutside) {  // the voxel centre nearest to that point
      best2 = std::min(best2, dist2(c, std::round(p[0]), std::round(p[1]), std::round(p[2])));
      return;
    }
    if (dist2(c, p[0], p[1], p[2]) >= best2) return;
    for (int w = 0; w < 8; ++w)  // the outside voxels, found once at construction
      for (std::uint64_t bits = outsideVoxels[i][w]; bits; bits &= bits - 1) {
        const int k = w * 64 + __builtin_ctzll(bits);
        best2 = std::min(best2, dist2(c, double(lo[0] + (k >> 6)), double(lo[1] + ((k >> 3) & 7)), double(lo[2] + (k & 7))));
      }
  }

  // The blocks next to c's own (and it): where a nearest voxel off the surface blocks can lie.
  void measureAround(const std::array<double, 3>& c, double& best2) const {
    const auto& nb = fs.blocks();
    std::int64_t cb[3];
    for (int a = 0; a < 3; ++a) cb[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(c[a])) >> 3, 0, nb[a] - 1);
    for (std::int64_t bz = std::max<std::int64_t>(0, cb[2] - 1); bz <= std::min(nb[2] - 1, cb[2] + 1); ++bz)
      for (std::int64_t by = std::max<std::int64_t>(0, cb[1] - 1); by <= std::min(nb[1] - 1, cb[1] + 1); ++by)
        for (std::int64_t bx = std::max<std::int64_t>(0, cb[0] - 1); bx <= std::min(nb[0] - 1, cb[0] + 1); ++bx) {
          const std::int64_t b = (bz * nb[1] + by) * nb[0] + bx;
          if (kind[b] == kNoOutside) continue;
          // The surface blocks are in block order.
          const std::size_t i = kind[b] == kSomeOutside ? std::size_t(std::lower_bound(surface.begin(), surface.end(), b) - surface.begin()) : 0;
          measureBlock(b, i, c, best2);
        }
  }

  // nanoflann's result set for one query: each surface block whose centre is within the best
  // distance so far plus the half-diagonal is measured as the search meets it.
  class NearestOutside {
   public:
    NearestOutside(const Impl& impl, const std::array<double, 3>& c, double& best2) : impl_(impl), c_(c), best2_(best2) {}
    bool full() const { return true; }
    double worstDist() const {
      if (!std::isfinite(best2_)) return std::numeric_limits<double>::infinity();
      const double r = std::sqrt(best2_) + impl_.halfDiagonal;
      return r * r;
    }
    bool addPoint(double, std::uint32_t i) {
      impl_.measureBlock(impl_.surface[i], i, c_, best2_);
      return true;
    }

   private:
    const Impl& impl_;
    const std::array<double, 3>& c_;
    double& best2_;
  };

  double distance(const std::array<double, 3>& c) const {
    double best2 = std::numeric_limits<double>::infinity();
    measureAround(c, best2);
    if (tree) {
      NearestOutside result(*this, c, best2);
      const double query[3] = {c[0] * spacing[0], c[1] * spacing[1], c[2] * spacing[2]};
      tree->findNeighbors(result, query, nanoflann::SearchParams());
    }
    return std::sqrt(best2);
  }
};

OutsideDistance::OutsideDistance(const FeatureSize& fs, const std::vector<std::uint8_t>& outsideRegion,
                                 const std::array<double, 3>& spacing)
    : impl_(std::make_unique<Impl>(fs, outsideRegion, spacing)) {}

OutsideDistance::~OutsideDistance() = default;

std::size_t OutsideDistance::surfaceBlocks() const { return impl_->surface.size(); }

double OutsideDistance::operator()(const std::array<double, 3>& c) const { return impl_->distance(c); }

}  // namespace ctvdb::sparse
