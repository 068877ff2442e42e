#include "gpu/block_culling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctvdb::gpu {

void dilateOverNeighbours(const sparse::LeafStats& stats, std::vector<float>* lo, std::vector<float>* hi) {
  const auto& n = stats.blocks;
  std::vector<float> tlo(lo->size()), thi(hi->size());
  const std::int64_t stride[3] = {1, n[0], n[0] * n[1]};
  for (int a = 0; a < 3; ++a) {
    for (std::int64_t bz = 0; bz < n[2]; ++bz)
      for (std::int64_t by = 0; by < n[1]; ++by)
        for (std::int64_t bx = 0; bx < n[0]; ++bx) {
          const std::int64_t c[3] = {bx, by, bz};
          const std::int64_t i = stats.index(bx, by, bz);
          float l = (*lo)[i], h = (*hi)[i];
          if (c[a] > 0) {
            l = std::min(l, (*lo)[i - stride[a]]);
            h = std::max(h, (*hi)[i - stride[a]]);
          }
          if (c[a] + 1 < n[a]) {
            l = std::min(l, (*lo)[i + stride[a]]);
            h = std::max(h, (*hi)[i + stride[a]]);
          }
          tlo[i] = l;
          thi[i] = h;
        }
    lo->swap(tlo);
    hi->swap(thi);
  }
}

std::vector<float> upperNeighbourMax(const sparse::LeafStats& stats, std::vector<float> values) {
  const auto& n = stats.blocks;
  const std::int64_t stride[3] = {1, n[0], n[0] * n[1]};
  std::vector<float> next(values.size());
  for (int a = 0; a < 3; ++a) {  // separable: the max with the next block along each axis in turn
    for (std::int64_t bz = 0; bz < n[2]; ++bz)
      for (std::int64_t by = 0; by < n[1]; ++by)
        for (std::int64_t bx = 0; bx < n[0]; ++bx) {
          const std::int64_t c[3] = {bx, by, bz};
          const std::int64_t i = stats.index(bx, by, bz);
          next[i] = c[a] + 1 < n[a] ? std::max(values[i], values[i + stride[a]]) : values[i];
        }
    values.swap(next);
  }
  return values;
}

BlockRanges neighbourhoodRanges(const sparse::LeafStats& stats) {
  BlockRanges r{stats.minValue, stats.maxValue};
  dilateOverNeighbours(stats, &r.lo, &r.hi);
  return r;
}

namespace {

double normalized(double v, double vmin, double vmax) {
  const double range = vmax - vmin;
  if (!(range > 0)) return 0.0;  // a constant scan: everything is at t = 0 (as the raycasters do)
  return (v - vmin) / range;
}

}  // namespace

OpacitySat1D::OpacitySat1D(const std::vector<float>& alpha) : sum_(alpha.size() + 1, 0) {
  for (std::size_t i = 0; i < alpha.size(); ++i) sum_[i + 1] = sum_[i] + (alpha[i] > 0.0f ? 1u : 0u);
}

bool OpacitySat1D::anyVisible(double tMin, double tMax) const {
  const std::int64_t n = static_cast<std::int64_t>(sum_.size()) - 1;
  if (n <= 0) return false;
  if (std::isnan(tMin) || std::isnan(tMax)) return sum_[n] > 0;
  if (tMin > tMax) std::swap(tMin, tMax);
  tMin = std::clamp(tMin, 0.0, 1.0);
  tMax = std::clamp(tMax, 0.0, 1.0);
  // A linear lookup at t blends entries floor(t (n-1)) and ceil(t (n-1)).
  const std::int64_t lo = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(tMin * (n - 1))), 0, n - 1);
  const std::int64_t hi = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(tMax * (n - 1))), 0, n - 1);
  return sum_[hi + 1] - sum_[lo] > 0;
}

std::vector<std::uint8_t> activeBlocks(const BlockRanges& ranges, const OpacitySat1D& sat, double vmin, double vmax) {
  const auto& lo = ranges.lo;
  const auto& hi = ranges.hi;
  std::vector<std::uint8_t> active(lo.size(), 0);
  for (std::size_t i = 0; i < lo.size(); ++i)
    active[i] = sat.anyVisible(normalized(lo[i], vmin, vmax), normalized(hi[i], vmin, vmax)) ? 1 : 0;
  return active;
}

std::vector<std::uint8_t> activeBlocksIso(const BlockRanges& ranges, double isoValue) {
  const auto& hi = ranges.hi;
  std::vector<std::uint8_t> active(hi.size(), 0);
  // Not lo <= iso <= hi: a ray that starts inside material (at a clip face or the volume's face)
  // hits at its first sample, so a block wholly above the iso value must stay active too.
  for (std::size_t i = 0; i < hi.size(); ++i) active[i] = isoValue <= hi[i] ? 1 : 0;
  return active;
}

}  // namespace ctvdb::gpu
