// One full 8^3 block of a slab (8 slices, x fastest) into a leaf's order (x slowest, z fastest):
// eight 8x8 transposes, one per y, of the block's z x x rows, with the block's min and max on
// the way. For 8- and 16-bit voxels stored as they are read, or int16 stored as uint16 (+32768,
// which for 16 bits is flipping the top bit). SSE2 where the compiler has it (every x86-64), a
// plain loop elsewhere; both give the same bytes. No OpenVDB here.
#pragma once
#include <cstdint>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ctvdb::sparse {

// The stored value of an integer voxel as read: the same bits, or int16 + 32768.
template <typename SrcT, typename ValueT>
constexpr ValueT storedBits(SrcT v) {
  if constexpr (std::is_same_v<SrcT, std::int16_t>) return static_cast<ValueT>(static_cast<std::uint16_t>(v) ^ 0x8000u);
  else return static_cast<ValueT>(v);
}

// Writes block (x0, y0) of `slab` (rows of nx voxels, ny rows a slice) into `leaf` (512 values,
// index x * 64 + y * 8 + z) and its smallest and largest stored values into lo and hi.
template <typename SrcT, typename ValueT>
void transposeBlockPortable(const SrcT* slab, std::int64_t nx, std::int64_t ny, std::int64_t x0, std::int64_t y0,
                            ValueT* leaf, ValueT* lo, ValueT* hi) {
  ValueT mn = storedBits<SrcT, ValueT>(slab[y0 * nx + x0]), mx = mn;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y) {
      const SrcT* row = slab + (static_cast<std::int64_t>(z) * ny + y0 + y) * nx + x0;
      for (int x = 0; x < 8; ++x) {
        const ValueT s = storedBits<SrcT, ValueT>(row[x]);
        mn = s < mn ? s : mn;
        mx = s > mx ? s : mx;
        leaf[(x << 6) | (y << 3) | z] = s;
      }
    }
  *lo = mn;
  *hi = mx;
}

#if defined(__SSE2__)
namespace detail {

// 8 rows of 8 16-bit values (r[z] holds x = 0..7) into 8 rows holding z = 0..7 for each x.
inline void transpose8x16(const __m128i r[8], __m128i o[8]) {
  const __m128i t0 = _mm_unpacklo_epi16(r[0], r[1]), t1 = _mm_unpackhi_epi16(r[0], r[1]);
  const __m128i t2 = _mm_unpacklo_epi16(r[2], r[3]), t3 = _mm_unpackhi_epi16(r[2], r[3]);
  const __m128i t4 = _mm_unpacklo_epi16(r[4], r[5]), t5 = _mm_unpackhi_epi16(r[4], r[5]);
  const __m128i t6 = _mm_unpacklo_epi16(r[6], r[7]), t7 = _mm_unpackhi_epi16(r[6], r[7]);
  const __m128i u0 = _mm_unpacklo_epi32(t0, t2), u1 = _mm_unpackhi_epi32(t0, t2);
  const __m128i u2 = _mm_unpacklo_epi32(t1, t3), u3 = _mm_unpackhi_epi32(t1, t3);
  const __m128i u4 = _mm_unpacklo_epi32(t4, t6), u5 = _mm_unpackhi_epi32(t4, t6);
  const __m128i u6 = _mm_unpacklo_epi32(t5, t7), u7 = _mm_unpackhi_epi32(t5, t7);
  o[0] = _mm_unpacklo_epi64(u0, u4);
  o[1] = _mm_unpackhi_epi64(u0, u4);
  o[2] = _mm_unpacklo_epi64(u1, u5);
  o[3] = _mm_unpackhi_epi64(u1, u5);
  o[4] = _mm_unpacklo_epi64(u2, u6);
  o[5] = _mm_unpackhi_epi64(u2, u6);
  o[6] = _mm_unpacklo_epi64(u3, u7);
  o[7] = _mm_unpackhi_epi64(u3, u7);
}

// 16-bit voxels; flip is 0x8000 for int16 read into uint16 storage.
inline void transposeBlock16(const std::uint16_t* slab, std::int64_t nx, std::int64_t ny, std::int64_t x0,
                             std::int64_t y0, std::uint16_t flip, std::uint16_t* leaf, std::uint16_t* lo,
                             std::uint16_t* hi) {
  const __m128i flipV = _mm_set1_epi16(static_cast<short>(flip));
  const __m128i sign = _mm_set1_epi16(static_cast<short>(0x8000));  // unsigned order as signed
  __m128i mn = _mm_set1_epi16(0x7FFF), mx = _mm_set1_epi16(static_cast<short>(0x8000));
  for (int y = 0; y < 8; ++y) {
    __m128i r[8], o[8];
    for (int z = 0; z < 8; ++z) {
      const std::uint16_t* row = slab + (static_cast<std::int64_t>(z) * ny + y0 + y) * nx + x0;
      r[z] = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row)), flipV);
      const __m128i s = _mm_xor_si128(r[z], sign);
      mn = _mm_min_epi16(mn, s);
      mx = _mm_max_epi16(mx, s);
    }
    transpose8x16(r, o);
    for (int x = 0; x < 8; ++x) _mm_storeu_si128(reinterpret_cast<__m128i*>(leaf + (x << 6) + (y << 3)), o[x]);
  }
  alignas(16) std::uint16_t a[8], b[8];
  _mm_store_si128(reinterpret_cast<__m128i*>(a), _mm_xor_si128(mn, sign));
  _mm_store_si128(reinterpret_cast<__m128i*>(b), _mm_xor_si128(mx, sign));
  std::uint16_t l = a[0], h = b[0];
  for (int i = 1; i < 8; ++i) {
    l = a[i] < l ? a[i] : l;
    h = b[i] > h ? b[i] : h;
  }
  *lo = l;
  *hi = h;
}

inline void transposeBlock8(const std::uint8_t* slab, std::int64_t nx, std::int64_t ny, std::int64_t x0,
                            std::int64_t y0, std::uint8_t* leaf, std::uint8_t* lo, std::uint8_t* hi) {
  __m128i mn = _mm_set1_epi8(static_cast<char>(0xFF)), mx = _mm_setzero_si128();
  for (int y = 0; y < 8; ++y) {
    __m128i r[8];
    for (int z = 0; z < 8; ++z) {
      const std::uint8_t* row = slab + (static_cast<std::int64_t>(z) * ny + y0 + y) * nx + x0;
      r[z] = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row));
      mn = _mm_min_epu8(mn, r[z]);
      mx = _mm_max_epu8(mx, r[z]);
    }
    const __m128i t0 = _mm_unpacklo_epi8(r[0], r[1]), t1 = _mm_unpacklo_epi8(r[2], r[3]);
    const __m128i t2 = _mm_unpacklo_epi8(r[4], r[5]), t3 = _mm_unpacklo_epi8(r[6], r[7]);
    const __m128i u0 = _mm_unpacklo_epi16(t0, t1), u1 = _mm_unpackhi_epi16(t0, t1);
    const __m128i u2 = _mm_unpacklo_epi16(t2, t3), u3 = _mm_unpackhi_epi16(t2, t3);
    const __m128i v[4] = {_mm_unpacklo_epi32(u0, u2), _mm_unpackhi_epi32(u0, u2), _mm_unpacklo_epi32(u1, u3),
                          _mm_unpackhi_epi32(u1, u3)};
    for (int k = 0; k < 4; ++k) {  // v[k] holds x = 2k and 2k + 1, z = 0..7 each
      _mm_storel_epi64(reinterpret_cast<__m128i*>(leaf + ((2 * k) << 6) + (y << 3)), v[k]);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(leaf + ((2 * k + 1) << 6) + (y << 3)), _mm_unpackhi_epi64(v[k], v[k]));
    }
  }
  alignas(16) std::uint8_t a[16], b[16];
  _mm_store_si128(reinterpret_cast<__m128i*>(a), mn);
  _mm_store_si128(reinterpret_cast<__m128i*>(b), mx);
  std::uint8_t l = a[0], h = b[0];
  for (int i = 1; i < 8; ++i) {  // the low 8 lanes: the rows were 8 bytes
    l = a[i] < l ? a[i] : l;
    h = b[i] > h ? b[i] : h;
  }
  *lo = l;
  *hi = h;
}

}  // namespace detail
#endif

// The fast path when there is one; else the plain loop.
template <typename SrcT, typename ValueT>
void transposeBlock(const SrcT* slab, std::int64_t nx, std::int64_t ny, std::int64_t x0, std::int64_t y0, ValueT* leaf,
                    ValueT* lo, ValueT* hi) {
#if defined(__SSE2__)
  if constexpr (sizeof(SrcT) == 2 && sizeof(ValueT) == 2) {
    detail::transposeBlock16(reinterpret_cast<const std::uint16_t*>(slab), nx, ny, x0, y0,
                             std::is_same_v<SrcT, std::int16_t> ? 0x8000 : 0, reinterpret_cast<std::uint16_t*>(leaf),
                             reinterpret_cast<std::uint16_t*>(lo), reinterpret_cast<std::uint16_t*>(hi));
    return;
  } else if constexpr (sizeof(SrcT) == 1 && sizeof(ValueT) == 1) {
    detail::transposeBlock8(reinterpret_cast<const std::uint8_t*>(slab), nx, ny, x0, y0,
                            reinterpret_cast<std::uint8_t*>(leaf), reinterpret_cast<std::uint8_t*>(lo),
                            reinterpret_cast<std::uint8_t*>(hi));
    return;
  }
#endif
  transposeBlockPortable(slab, nx, ny, x0, y0, leaf, lo, hi);
}

}  // namespace ctvdb::sparse
