#include "sparse/slab_stats.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "sparse/block_gradient.h"
#include "sparse/simd_clones.h"

namespace ctvdb::sparse {
namespace {

// One row of a slice along x: each voxel's squared gradient magnitude, as visitBlockGradients
// computes it (int32 differences, then the division by twice the spacing or the product with its
// exact reciprocal, the same sum), with indices outside the scan clamped to the border, kept in
// colMax[x] where larger (so that no row of gradients is stored and read again). The square root
// is taken once per block, of the largest: sqrt is correctly rounded, so it is monotonic and
// sqrt(max) is the max of the square roots, bit for bit.
template <bool kExact, typename T>
CTVDB_AVX2_CLONES void rowSquaredGradientMax(const T* zm, const T* c, const T* zp, const T* ym, const T* yp,
                                             std::int64_t nx, const GradientScale& s, double* colMax) {
  using W = std::int32_t;
  const GradientScale local = s;
  auto keep = [&](std::int64_t x, std::int64_t xm, std::int64_t xp) {
    const double g = squaredGradient<kExact>(local, static_cast<double>(static_cast<W>(c[xp]) - static_cast<W>(c[xm])),
                                             static_cast<double>(static_cast<W>(yp[x]) - static_cast<W>(ym[x])),
                                             static_cast<double>(static_cast<W>(zp[x]) - static_cast<W>(zm[x])));
    colMax[x] = std::max(colMax[x], g);
  };
  if (nx == 1) {
    keep(0, 0, 0);
    return;
  }
  keep(0, 0, 1);
  for (std::int64_t x = 1; x + 1 < nx; ++x) keep(x, x - 1, x + 1);  // vectorizes
  keep(nx - 1, nx - 2, nx - 1);
}

// m[b] = max(m[b], g[8b .. 8b + 7]) for the row's blocks (its last one may be narrower).
CTVDB_AVX2_CLONES void blockMaxima(const double* g, std::int64_t nx, double* m) {
  const std::int64_t fullBlocks = nx / 8;
  for (std::int64_t bx = 0; bx < fullBlocks; ++bx) {  // eight a block: unrolled
    double v = m[bx];
    for (int k = 0; k < 8; ++k) v = std::max(v, g[bx * 8 + k]);
    m[bx] = v;
  }
  for (std::int64_t x = fullBlocks * 8; x < nx; ++x) m[fullBlocks] = std::max(m[fullBlocks], g[x]);
}

// lo[x] = min(lo[x], row[x]) and hi[x] = max(hi[x], row[x]) along a row.
template <typename T>
CTVDB_AVX2_CLONES void rowMinMax(const T* row, std::int64_t nx, T* lo, T* hi) {
  for (std::int64_t x = 0; x < nx; ++x) {
    lo[x] = std::min(lo[x], row[x]);
    hi[x] = std::max(hi[x], row[x]);
  }
}

template <typename T>
class SlabStatsT final : public SlabStats {
 public:
  SlabStatsT(const io::ScanInfo& scan, std::int64_t bz0, std::int64_t bz1)
      : scan_(scan), scale_(scan.spacing), bz0_(bz0), bz1_(bz1) {
    for (int a = 0; a < 3; ++a) nb_[a] = (scan.dims[a] + 7) / 8;
    bz1_ = std::min(bz1_, nb_[2]);
    out_.firstLayer = bz0_ + (bz0_ > 0 ? 1 : 0);  // a window's first layer lacks the slice below
    const std::int64_t last = bz1_ - (bz1_ < nb_[2] ? 1 : 0);
    out_.layers = std::max<std::int64_t>(0, last - out_.firstLayer);
    const std::size_t n = static_cast<std::size_t>(out_.layers * perLayer());
    out_.minValue.assign(n, 0.f);
    out_.maxValue.assign(n, 0.f);
    out_.maxGradient.assign(n, 0.f);
    for (auto& g : open_) g.assign(static_cast<std::size_t>(perLayer()), 0.0);
    const std::size_t slice = static_cast<std::size_t>(scan.sliceVoxels());
    below_.resize(slice);
    last_.resize(slice);
  }

  void add(std::int64_t bz, const void* data) override {
    const T* slab = static_cast<const T*>(data);
    const std::int64_t sliceVoxels = scan_.sliceVoxels();
    const std::int64_t nzs = std::min<std::int64_t>(8, scan_.dims[2] - bz * 8);
    const bool scanEnd = bz * 8 + nzs == scan_.dims[2];
    const bool havePrevious = bz > bz0_;  // its last two slices are in below_ and last_
    auto slice = [&](std::int64_t i) { return slab + i * sliceVoxels; };
    std::vector<double>& mine = open_[bz & 1];
    std::vector<double>& previous = open_[(bz + 1) & 1];
    std::fill(mine.begin(), mine.end(), 0.0);
    const std::int64_t layerIndex = bz - out_.firstLayer;
    const bool exact = layerIndex >= 0 && layerIndex < out_.layers;
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb_[1]), [&](const auto& r) {
      std::vector<double> g(static_cast<std::size_t>(scan_.dims[0]));
      std::vector<T> lo(g.size()), hi(g.size());
      for (std::int64_t by = r.begin(); by != r.end(); ++by) {
        // The last slice of the layer below, now that its slice above has come.
        if (havePrevious && bz - 1 >= out_.firstLayer)
          slice8(by, below_.data(), last_.data(), slice(0), previous, g);
        if (!exact) continue;
        for (std::int64_t i = 0; i < nzs; ++i) {
          if (i == nzs - 1 && !scanEnd) break;  // its slice above is in the next slab
          const T* zm = i > 0 ? slice(i - 1) : (havePrevious ? last_.data() : slice(0));
          const T* zp = i + 1 < nzs ? slice(i + 1) : slice(i);
          slice8(by, zm, slice(i), zp, mine, g);
        }
        valueRange(by, slab, nzs, layerIndex, lo, hi);
      }
    });
    if (havePrevious && bz - 1 >= out_.firstLayer && bz - 1 - out_.firstLayer < out_.layers)
      emit(bz - 1 - out_.firstLayer, previous);
    if (exact && scanEnd) emit(layerIndex, mine);
    if (nzs >= 2) {
      std::memcpy(below_.data(), slice(nzs - 2), below_.size() * sizeof(T));
      std::memcpy(last_.data(), slice(nzs - 1), last_.size() * sizeof(T));
    }
  }

  LayerStats finish() override { return std::move(out_); }

 private:
  std::int64_t perLayer() const { return nb_[0] * nb_[1]; }

  // The largest squared gradients of slice c's rows of block row by (its slices below and above:
  // zm, zp), per x over the rows in colMax, then per block into gmax.
  void slice8(std::int64_t by, const T* zm, const T* c, const T* zp, std::vector<double>& gmax,
              std::vector<double>& colMax) const {
    const std::int64_t nx = scan_.dims[0], ny = scan_.dims[1];
    std::fill(colMax.begin(), colMax.end(), 0.0);
    for (std::int64_t y = by * 8; y < std::min(ny, by * 8 + 8); ++y) {
      const std::int64_t o = y * nx, om = std::max<std::int64_t>(y - 1, 0) * nx, op = std::min(y + 1, ny - 1) * nx;
      if (scale_.exactReciprocal)
        rowSquaredGradientMax<true>(zm + o, c + o, zp + o, c + om, c + op, nx, scale_, colMax.data());
      else rowSquaredGradientMax<false>(zm + o, c + o, zp + o, c + om, c + op, nx, scale_, colMax.data());
    }
    blockMaxima(colMax.data(), nx, &gmax[static_cast<std::size_t>(by * nb_[0])]);
  }

  // The min and max of block row by of the layer, as read: per x over the block row's rows (a loop
  // that vectorizes), then per block over its eight x.
  void valueRange(std::int64_t by, const T* slab, std::int64_t nzs, std::int64_t layerIndex, std::vector<T>& lo,
                  std::vector<T>& hi) {
    const std::int64_t nx = scan_.dims[0], ny = scan_.dims[1];
    std::fill(lo.begin(), lo.end(), std::numeric_limits<T>::max());
    std::fill(hi.begin(), hi.end(), std::numeric_limits<T>::lowest());
    T* l = lo.data();
    T* h = hi.data();
    for (std::int64_t z = 0; z < nzs; ++z)
      for (std::int64_t y = by * 8; y < std::min(ny, by * 8 + 8); ++y) rowMinMax(slab + (z * ny + y) * nx, nx, l, h);
    const std::size_t k0 = static_cast<std::size_t>(layerIndex * perLayer() + by * nb_[0]);
    for (std::int64_t bx = 0; bx < nb_[0]; ++bx) {
      const std::int64_t x0 = bx * 8, x1 = std::min<std::int64_t>(nx, x0 + 8);
      const T blockLo = *std::min_element(l + x0, l + x1), blockHi = *std::max_element(h + x0, h + x1);
      out_.minValue[k0 + bx] = static_cast<float>(static_cast<double>(blockLo));
      out_.maxValue[k0 + bx] = static_cast<float>(static_cast<double>(blockHi));
    }
  }

  void emit(std::int64_t layerIndex, const std::vector<double>& gmax) {
    const std::size_t k0 = static_cast<std::size_t>(layerIndex * perLayer());
    for (std::size_t k = 0; k < gmax.size(); ++k) {
      const double g = std::sqrt(gmax[k]);
      out_.maxGradient[k0 + k] = static_cast<float>(g);
      out_.gradientMax = std::max(out_.gradientMax, g);
    }
  }

  io::ScanInfo scan_;
  GradientScale scale_;
  std::int64_t nb_[3];
  std::int64_t bz0_, bz1_;
  LayerStats out_;
  std::vector<double> open_[2];  // largest squared gradients of the layer below (awaiting its last slice) and this one
  std::vector<T> below_, last_;  // the previous slab's last two slices
};

}  // namespace

bool SlabStats::streams(const io::ScanInfo& scan, bool airBelow) {
  return !airBelow && (scan.type == io::VoxelType::UInt8 || scan.type == io::VoxelType::UInt16 ||
                       scan.type == io::VoxelType::Int16);
}

std::unique_ptr<SlabStats> SlabStats::create(const io::ScanInfo& scan, std::int64_t bz0, std::int64_t bz1) {
  switch (scan.type) {
    case io::VoxelType::UInt8: return std::make_unique<SlabStatsT<std::uint8_t>>(scan, bz0, bz1);
    case io::VoxelType::UInt16: return std::make_unique<SlabStatsT<std::uint16_t>>(scan, bz0, bz1);
    case io::VoxelType::Int16: return std::make_unique<SlabStatsT<std::int16_t>>(scan, bz0, bz1);
    default: return nullptr;
  }
}

}  // namespace ctvdb::sparse
