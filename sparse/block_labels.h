// The node label of every voxel of one 8^3 block that holds more than one region (feature size,
// sparse/feature_size.h), bit-packed at the narrowest of 1, 2, 4, 8 or 16 bits that holds the
// block's region count. A block on a smooth surface holds two regions: 64 bytes instead of the
// 1024 of a 16-bit label per voxel. These labels are the part of a feature size that grows with
// the part's surface, scan-wide and in memory even out of core. No OpenVDB here.
#pragma once
#include <cassert>
#include <cstdint>
#include <memory>

namespace ctvdb::sparse {

class BlockLabels {
 public:
  static constexpr int kVoxels = 512;

  BlockLabels() = default;  // a uniform block: no labels
  // Packs labels[0..512), each < count (1 <= count <= 512).
  BlockLabels(const std::uint16_t* labels, int count) : log2Bits_(log2BitsFor(count)) {
    const int bits = 1 << log2Bits_;
    words_.reset(new std::uint64_t[wordCount()]());
    for (int o = 0; o < kVoxels; ++o) {
      assert(labels[o] < count);
      const int at = o * bits;
      words_[at >> 6] |= static_cast<std::uint64_t>(labels[o]) << (at & 63);
    }
  }

  explicit operator bool() const { return words_ != nullptr; }
  std::uint32_t operator[](int o) const {
    const int bits = 1 << log2Bits_;
    const int at = o * bits;
    return static_cast<std::uint32_t>((words_[at >> 6] >> (at & 63)) & ((std::uint64_t(1) << bits) - 1));
  }
  int bitsPerVoxel() const { return words_ ? 1 << log2Bits_ : 0; }
  std::int64_t bytes() const { return words_ ? wordCount() * 8 : 0; }

  // The narrowest width, as a power of two of bits, for labels 0 .. count - 1.
  static int log2BitsFor(int count) {
    int log2 = 0;
    while (log2 < 4 && (1 << (1 << log2)) < count) ++log2;
    return log2;
  }

 private:
  int wordCount() const { return kVoxels * (1 << log2Bits_) / 64; }

  std::unique_ptr<std::uint64_t[]> words_;
  std::uint8_t log2Bits_ = 0;
};

}  // namespace ctvdb::sparse
