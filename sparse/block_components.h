// The connected components of equal class inside one 8^3 block (the feature size's phase A), by
// flood fill on bit masks: the block is 8 words of 64 bits, word x holding bit (y << 3) | z, so a
// voxel's bit is its leaf offset and a step along z, y or x is a shift by 1, a shift by 8 or the
// next word. A component grows from its first voxel by dilating its mask (6 neighbours, or the
// 3x3x3 box for 26, which is separable) within its class's mask until it stops changing.
// Components are numbered in order of their first voxel (leaf order): the numbering depends on
// the partition only, not on how it was found. No OpenVDB here.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>

namespace ctvdb::sparse {

constexpr std::uint8_t kNoClass = 0xFF;  // a voxel outside the block's extent

// label[o] for every voxel o with a class (cls[o] != kNoClass), the number of its component;
// firstVoxel[k], component k's first voxel. Returns the number of components.
inline int labelBlockComponents(const std::uint8_t (&cls)[512], bool connectivity26, std::uint16_t (&label)[512],
                                std::uint16_t (&firstVoxel)[512]) {
  using Mask = std::array<std::uint64_t, 8>;
  constexpr std::uint64_t kZ0 = 0x0101010101010101ull, kZ7 = 0x8080808080808080ull;
  // The mask of each class present, in order of first appearance.
  std::uint8_t slotOf[256];
  Mask classMask[256];
  int slots = 0;
  Mask unlabelled{};
  std::fill(std::begin(slotOf), std::end(slotOf), kNoClass);
  for (int o = 0; o < 512; ++o) {
    const std::uint8_t c = cls[o];
    if (c == kNoClass) continue;
    if (slotOf[c] == kNoClass) {
      slotOf[c] = static_cast<std::uint8_t>(slots);
      classMask[slots++].fill(0);
    }
    const std::uint64_t bit = std::uint64_t(1) << (o & 63);
    classMask[slotOf[c]][o >> 6] |= bit;
    unlabelled[o >> 6] |= bit;
  }
  int count = 0;
  for (int w = 0; w < 8; ++w)
    while (unlabelled[w]) {
      const int first = w * 64 + __builtin_ctzll(unlabelled[w]);
      const Mask& in = classMask[slotOf[cls[first]]];
      Mask comp{};
      comp[first >> 6] = std::uint64_t(1) << (first & 63);
      int lo = first >> 6, hi = lo;  // the words the component reaches
      for (bool grew = true; grew;) {
        grew = false;
        Mask along{};  // dilated along z and y (both directions), then across words (x)
        for (int x = lo; x <= hi; ++x) {
          const std::uint64_t m = comp[x];
          std::uint64_t a = m | ((m << 1) & ~kZ0) | ((m >> 1) & ~kZ7);
          if (connectivity26) a |= (a << 8) | (a >> 8);
          else a |= (m << 8) | (m >> 8);
          along[x] = a;
        }
        const int from = std::max(0, lo - 1), to = std::min(7, hi + 1);
        const Mask& side = connectivity26 ? along : comp;  // what a word takes from its neighbour words
        for (int x = from; x <= to; ++x) {
          const std::uint64_t across = (x - 1 >= lo ? side[x - 1] : 0) | (x + 1 <= hi ? side[x + 1] : 0);
          const std::uint64_t next = (along[x] | across | comp[x]) & in[x];
          if (next != comp[x]) {
            comp[x] = next;
            grew = true;
          }
        }
        if (comp[from]) lo = from;
        if (comp[to]) hi = to;
      }
      firstVoxel[count] = static_cast<std::uint16_t>(first);
      for (int x = lo; x <= hi; ++x) {
        unlabelled[x] &= ~comp[x];
        for (std::uint64_t bits = comp[x]; bits; bits &= bits - 1)
          label[x * 64 + __builtin_ctzll(bits)] = static_cast<std::uint16_t>(count);
      }
      ++count;
    }
  return count;
}

}  // namespace ctvdb::sparse
