// The 8^3 blocks a window must hold, where a job reads only some of them (the boxes of the
// candidates it measures): ingest builds these blocks of the slabs it reads and leaves the
// others out, so that a window's memory is that of its selected blocks, not of its layers.
// No OpenVDB here.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace ctvdb::sparse {

class BlockSelection {
 public:
  // Block layers [bz0, bz1) of a scan nbx x nby blocks wide, none selected.
  BlockSelection(std::int64_t nbx, std::int64_t nby, std::int64_t bz0, std::int64_t bz1)
      : nbx_(nbx), nby_(nby), bz0_(bz0), bz1_(std::max(bz0, bz1)),
        selected_(static_cast<std::size_t>(nbx * nby * (bz1_ - bz0_)), 0) {}

  // Selects every block that voxels [lo, hi] (inclusive, within the scan) reach, within the layers.
  void addBox(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi) {
    const std::int64_t z0 = std::max(lo[2] >> 3, bz0_), z1 = std::min((hi[2] >> 3) + 1, bz1_);
    for (std::int64_t bz = z0; bz < z1; ++bz)
      for (std::int64_t by = lo[1] >> 3; by <= hi[1] >> 3; ++by)
        for (std::int64_t bx = lo[0] >> 3; bx <= hi[0] >> 3; ++bx) {
          std::uint8_t& s = selected_[static_cast<std::size_t>(((bz - bz0_) * nby_ + by) * nbx_ + bx)];
          count_ += s == 0;
          s = 1;
        }
  }
  // Selects block b of the scan (its index, x fastest), within the layers.
  void addBlock(std::int64_t b) {
    const std::int64_t bz = b / (nbx_ * nby_);
    if (bz < bz0_ || bz >= bz1_) return;
    std::uint8_t& s = selected_[static_cast<std::size_t>(b - bz0_ * nbx_ * nby_)];
    count_ += s == 0;
    s = 1;
  }
  bool contains(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
    if (bz < bz0_ || bz >= bz1_ || bx < 0 || by < 0 || bx >= nbx_ || by >= nby_) return false;
    return selected_[static_cast<std::size_t>(((bz - bz0_) * nby_ + by) * nbx_ + bx)] != 0;
  }
  std::int64_t count() const { return count_; }

 private:
  std::int64_t nbx_, nby_, bz0_, bz1_;
  std::int64_t count_ = 0;
  std::vector<std::uint8_t> selected_;
};

}  // namespace ctvdb::sparse
