// The node label of every voxel of one 8^3 block that holds more than one region (feature size,
// sparse/feature_size.h), bit-packed at the narrowest of 1, 2, 4, 8 or 16 bits that holds the
// block's region count. A block on a smooth surface holds two regions: 64 bytes instead of the
// 1024 of a 16-bit label per voxel. These labels are the part of a feature size that grows with
// the part's surface, scan-wide and in memory even out of core. One word: the width is kept in
// the low bits of the (8-byte aligned) pointer, since a labelling holds one of these for every
// block while it is built (8 bytes a block, not 16: 65 MB on an 8 GB scan). No OpenVDB here.
#pragma once
#include <cassert>
#include <cstdint>

namespace ctvdb::sparse {

class BlockLabels {
 public:
  static constexpr int kVoxels = 512;

  BlockLabels() = default;  // a uniform block: no labels
  // Packs labels[0..512), each < count (1 <= count <= 512).
  BlockLabels(const std::uint16_t* labels, int count) {
    const int log2Bits = log2BitsFor(count), bits = 1 << log2Bits;
    auto* words = new std::uint64_t[wordCount(log2Bits)]();
    for (int o = 0; o < kVoxels; ++o) {
      assert(labels[o] < count);
      const int at = o * bits;
      words[at >> 6] |= static_cast<std::uint64_t>(labels[o]) << (at & 63);
    }
    tagged_ = reinterpret_cast<std::uintptr_t>(words) | static_cast<std::uintptr_t>(log2Bits);
  }
  BlockLabels(BlockLabels&& other) noexcept : tagged_(other.tagged_) { other.tagged_ = 0; }
  BlockLabels& operator=(BlockLabels&& other) noexcept {
    if (this != &other) {
      release();
      tagged_ = other.tagged_;
      other.tagged_ = 0;
    }
    return *this;
  }
  BlockLabels(const BlockLabels&) = delete;
  BlockLabels& operator=(const BlockLabels&) = delete;
  ~BlockLabels() { release(); }

  explicit operator bool() const { return tagged_ != 0; }
  std::uint32_t operator[](int o) const {
    const int bits = 1 << log2Bits();
    const int at = o * bits;
    return static_cast<std::uint32_t>((words()[at >> 6] >> (at & 63)) & ((std::uint64_t(1) << bits) - 1));
  }
  int bitsPerVoxel() const { return tagged_ ? 1 << log2Bits() : 0; }
  std::int64_t bytes() const { return tagged_ ? wordCount(log2Bits()) * 8 : 0; }

  // The narrowest width, as a power of two of bits, for labels 0 .. count - 1.
  static int log2BitsFor(int count) {
    int log2 = 0;
    while (log2 < 4 && (1 << (1 << log2)) < count) ++log2;
    return log2;
  }

 private:
  static constexpr std::uintptr_t kWidthMask = 7;  // the low bits an 8-byte aligned pointer leaves free
  static int wordCount(int log2Bits) { return kVoxels * (1 << log2Bits) / 64; }
  int log2Bits() const { return static_cast<int>(tagged_ & kWidthMask); }
  const std::uint64_t* words() const { return reinterpret_cast<const std::uint64_t*>(tagged_ & ~kWidthMask); }
  void release() {
    delete[] reinterpret_cast<std::uint64_t*>(tagged_ & ~kWidthMask);
    tagged_ = 0;
  }

  std::uintptr_t tagged_ = 0;
};

static_assert(sizeof(BlockLabels) == sizeof(void*), "one word a block");

}  // namespace ctvdb::sparse
