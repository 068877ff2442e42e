// LH traces stepped four at a time, one in each lane of AVX2 vectors of doubles: the vector form
// of sparse/lh_blocks.h's Tracer. Each lane does the scalar tracer's operations in the scalar
// tracer's order (products, sums, quotients and square roots, each rounded once: no FMA, which
// the "avx2" target leaves out), so every trace ends with the same bits. Samples read the
// block's SampleWindow, two lanes' rows to a load, transposed (faster than gathers here); a lane
// whose sample leaves the window takes the scalar fallback. Two groups of four lanes step side
// by side. The build targets the x86-64 baseline: lhLanesAvx2() says whether the CPU runs this.
#pragma once
#include <cmath>
#include <cstdint>

#include "sparse/leaf_layout.h"
#include "sparse/lh_trace.h"
#include "sparse/sample_window.h"
#include "sparse/trilinear_sampler.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(CTVDB_NO_CLONES)
#define CTVDB_LH_AVX2 1
#include <immintrin.h>
#endif

namespace ctvdb::sparse::lh_detail {

#ifdef CTVDB_LH_AVX2
#define CTVDB_AVX2_FN __attribute__((target("avx2"))) inline

inline bool lhLanesAvx2() { return __builtin_cpu_supports("avx2"); }

// The four lanes' traces: positions, gradients, the lowest-gradient sample, signs and steps.
struct LaneVectors {
  __m256d pos[3], g[3], bestMag2, bestValue, sign, steps, live;
};

// The trilinear sample of each lane (as trilinearFromRows computes it), from the window.
struct LaneSample {
  __m256d value, gradient[3], magnitude2;
};

// Lane l's bits set: blendv masks.
CTVDB_AVX2_FN __m256d laneMask(int l) {
  alignas(32) static const std::int64_t kMasks[4][4] = {{-1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, -1, 0}, {0, 0, 0, -1}};
  return _mm256_castsi256_pd(_mm256_load_si256(reinterpret_cast<const __m256i*>(kMasks[l])));
}

CTVDB_AVX2_FN __m256d setLane(__m256d v, int l, double x) { return _mm256_blendv_pd(v, _mm256_set1_pd(x), laneMask(l)); }

// Trace t into lane l (steps 0, live).
CTVDB_AVX2_FN void loadLane(LaneVectors& s, int l, const Trace& t) {
  for (int a = 0; a < 3; ++a) {
    s.pos[a] = setLane(s.pos[a], l, t.pos[a]);
    s.g[a] = setLane(s.g[a], l, t.g[a]);
  }
  s.bestMag2 = setLane(s.bestMag2, l, t.bestMag2);
  s.bestValue = setLane(s.bestValue, l, t.bestValue);
  s.sign = setLane(s.sign, l, t.sign);
  s.steps = setLane(s.steps, l, 0.0);
  s.live = _mm256_or_pd(s.live, laneMask(l));
}

// Tracer::advance in each lane: `next` and whether the lane moved (live, with a direction, and
// inside the scan).
CTVDB_AVX2_FN __m256d advanceLanes(const LaneVectors& s, const TraceConstants& c, __m256d (&next)[3]) {
  __m256d d[3];
  for (int a = 0; a < 3; ++a) d[a] = _mm256_mul_pd(s.g[a], _mm256_set1_pd(c.invSpacing[a]));
  const __m256d n2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d[0], d[0]), _mm256_mul_pd(d[1], d[1])), _mm256_mul_pd(d[2], d[2]));
  const __m256d n = _mm256_sqrt_pd(n2);
  // n > 0 and finite (n is not negative).
  __m256d moved = _mm256_and_pd(s.live, _mm256_and_pd(_mm256_cmp_pd(n, _mm256_setzero_pd(), _CMP_GT_OQ),
                                                      _mm256_cmp_pd(n, _mm256_set1_pd(HUGE_VAL), _CMP_LT_OQ)));
  const __m256d k = _mm256_div_pd(_mm256_mul_pd(s.sign, _mm256_set1_pd(c.step)), n);
  for (int a = 0; a < 3; ++a) {
    next[a] = _mm256_add_pd(s.pos[a], _mm256_mul_pd(k, d[a]));
    const __m256d inside = _mm256_and_pd(_mm256_cmp_pd(next[a], _mm256_setzero_pd(), _CMP_GE_OQ),
                                         _mm256_cmp_pd(next[a], _mm256_set1_pd(c.hi[a]), _CMP_LE_OQ));
    moved = _mm256_and_pd(moved, inside);
  }
  return moved;
}

// The window's voxels around each lane's position that a sample reads: v[i][j][k] holds, lane by
// lane, voxel (base - 1) + (i, j, k), SampleWindow::sample's rows(i, k)[j]. Rows i = 1, 2 at
// k = 1, 2 whole, the others' j = 1, 2 only (trilinearFromRows reads no more).
struct LaneVoxels {
  static constexpr int kSide = 3 * kLeafDim;  // SampleWindow's
  __m256d v[4][4][4];
};

// v(i, j0 .. j0 + 1, k) of the four lanes: each lane's two voxels side by side in the window
// (y fastest), two lanes to a load, transposed into one vector per j.
CTVDB_AVX2_FN void loadPairs(const double* const (&row)[4], int k, int j0, __m256d& a, __m256d& b) {
  const int o = k * LaneVoxels::kSide + j0;
  const __m256d even = _mm256_loadu2_m128d(row[2] + o, row[0] + o);  // lanes 0 and 2
  const __m256d odd = _mm256_loadu2_m128d(row[3] + o, row[1] + o);   // lanes 1 and 3
  a = _mm256_unpacklo_pd(even, odd);
  b = _mm256_unpackhi_pd(even, odd);
}

// The voxels of the lanes whose window indices of base - 1 are w (each 0 .. kSide - 4).
CTVDB_AVX2_FN void loadLaneVoxels(const double* voxels, const int* rowOffsets, const __m128i (&w)[3], LaneVoxels& out) {
  alignas(16) int wx[4], o[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(wx), w[0]);
  _mm_store_si128(reinterpret_cast<__m128i*>(o), _mm_add_epi32(_mm_mullo_epi32(w[2], _mm_set1_epi32(LaneVoxels::kSide)), w[1]));
  const double* row[4][4];  // [i][lane]
#pragma GCC unroll 4
  for (int i = 0; i < 4; ++i)
#pragma GCC unroll 4
    for (int l = 0; l < 4; ++l) row[i][l] = voxels + o[l] + rowOffsets[wx[l] + i];
  auto& v = out.v;
  for (int i : {1, 2}) {
    loadPairs(row[i], 1, 0, v[i][0][1], v[i][1][1]);
    loadPairs(row[i], 1, 2, v[i][2][1], v[i][3][1]);
    loadPairs(row[i], 2, 0, v[i][0][2], v[i][1][2]);
    loadPairs(row[i], 2, 2, v[i][2][2], v[i][3][2]);
    loadPairs(row[i], 0, 1, v[i][1][0], v[i][2][0]);
    loadPairs(row[i], 3, 1, v[i][1][3], v[i][2][3]);
  }
  for (int i : {0, 3}) {
    loadPairs(row[i], 1, 1, v[i][1][1], v[i][2][1]);
    loadPairs(row[i], 2, 1, v[i][1][2], v[i][2][2]);
  }
}

// The trilinear weights of each lane: w0 = 1 - f, w1 = f per axis.
struct LaneWeights {
  __m256d x0, x1, y0, y1, z0, z1;
};

// trilinearFromRows' zr(i, j): along z between k = 1 and 2.
CTVDB_AVX2_FN __m256d alongZ(const LaneVoxels& r, const LaneWeights& w, int i, int j) {
  return _mm256_add_pd(_mm256_mul_pd(w.z0, r.v[i][j][1]), _mm256_mul_pd(w.z1, r.v[i][j][2]));
}

// Its z difference of row (i, j): w0 (v(k=2) - v(k=0)) + w1 (v(k=3) - v(k=1)).
CTVDB_AVX2_FN __m256d zDifference(const LaneVoxels& r, const LaneWeights& w, int i, int j) {
  const auto& v = r.v[i][j];
  return _mm256_add_pd(_mm256_mul_pd(w.z0, _mm256_sub_pd(v[2], v[0])), _mm256_mul_pd(w.z1, _mm256_sub_pd(v[3], v[1])));
}

// y0 a + y1 b, then x0 (that of row i) + x1 (that of row i + 1): alongY and bilinear.
CTVDB_AVX2_FN __m256d alongY(const LaneWeights& w, __m256d a, __m256d b) {
  return _mm256_add_pd(_mm256_mul_pd(a, w.y0), _mm256_mul_pd(b, w.y1));
}
CTVDB_AVX2_FN __m256d alongX(const LaneWeights& w, __m256d first, __m256d second) {
  return _mm256_add_pd(_mm256_mul_pd(w.x0, first), _mm256_mul_pd(w.x1, second));
}

// trilinearFromRows in each lane, the same operations in the same order: the value, the voxel
// differences along x, y and z, then the gradient and its squared magnitude.
CTVDB_AVX2_FN void trilinearLanes(const LaneVoxels& r, const LaneWeights& w, const GradientScale& scale, LaneSample& out) {
  __m256d z[4][4];  // z[i][j]: the z-interpolated rows that the sample reads
  for (int j = 1; j <= 2; ++j) {
    z[0][j] = alongZ(r, w, 0, j);
    z[3][j] = alongZ(r, w, 3, j);
  }
  for (int i = 1; i <= 2; ++i)
    for (int j = 0; j < 4; ++j) z[i][j] = alongZ(r, w, i, j);
  out.value = alongX(w, alongY(w, z[1][1], z[1][2]), alongY(w, z[2][1], z[2][2]));
  const __m256d d[3] = {
      alongX(w, alongY(w, _mm256_sub_pd(z[2][1], z[0][1]), _mm256_sub_pd(z[2][2], z[0][2])),
             alongY(w, _mm256_sub_pd(z[3][1], z[1][1]), _mm256_sub_pd(z[3][2], z[1][2]))),
      alongX(w, alongY(w, _mm256_sub_pd(z[1][2], z[1][0]), _mm256_sub_pd(z[1][3], z[1][1])),
             alongY(w, _mm256_sub_pd(z[2][2], z[2][0]), _mm256_sub_pd(z[2][3], z[2][1]))),
      alongX(w, alongY(w, zDifference(r, w, 1, 1), zDifference(r, w, 1, 2)),
             alongY(w, zDifference(r, w, 2, 1), zDifference(r, w, 2, 2)))};
  for (int a = 0; a < 3; ++a)
    out.gradient[a] = scale.exactReciprocal ? _mm256_mul_pd(d[a], _mm256_set1_pd(scale.reciprocal[a]))
                                            : _mm256_div_pd(d[a], _mm256_set1_pd(scale.twice[a]));
  const __m256d* g = out.gradient;
  out.magnitude2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(g[0], g[0]), _mm256_mul_pd(g[1], g[1])), _mm256_mul_pd(g[2], g[2]));
}

// SampleWindow::sample in each lane: the samples, and which lanes the window holds (the others'
// samples are garbage; their loads stay inside the window).
template <typename TreeT>
CTVDB_AVX2_FN __m256d sampleLanes(const SampleWindow<TreeT>& window, const GradientScale& scale, const __m256d (&p)[3],
                                  LaneSample& out) {
  constexpr int kSide = LaneVoxels::kSide;
  __m256d f[3];
  __m128i w[3], held = _mm_set1_epi32(-1);
  for (int a = 0; a < 3; ++a) {
    const __m256d fl = _mm256_floor_pd(p[a]);
    f[a] = _mm256_sub_pd(p[a], fl);
    // The window index of voxel base - 1; the window holds base - 1 .. base + 2 when it is 0 .. kSide - 4.
    w[a] = _mm_sub_epi32(_mm256_cvttpd_epi32(fl), _mm_set1_epi32(static_cast<int>(window.low()[a] + 1)));
    held = _mm_and_si128(held, _mm_and_si128(_mm_cmpgt_epi32(w[a], _mm_set1_epi32(-1)),
                                              _mm_cmplt_epi32(w[a], _mm_set1_epi32(kSide - 3))));
    w[a] = _mm_min_epi32(_mm_max_epi32(w[a], _mm_setzero_si128()), _mm_set1_epi32(kSide - 4));
  }
  LaneVoxels r;
  loadLaneVoxels(window.voxels(), window.rowOffsets(), w, r);
  const __m256d one = _mm256_set1_pd(1.0);
  const LaneWeights lw{_mm256_sub_pd(one, f[0]), f[0], _mm256_sub_pd(one, f[1]), f[1], _mm256_sub_pd(one, f[2]), f[2]};
  trilinearLanes(r, lw, scale, out);
  return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(held));
}

// Four lanes and the traces in them (null: an empty lane).
struct Lanes {
  LaneVectors v;
  Trace* trace[4] = {};
  int active = 0;
};

// Lane l's trace has ended (or the lane is empty): the next of `traces` from `waiting` on that
// is not yet done takes the lane, or it stays empty.
template <int N>
CTVDB_AVX2_FN void refillLane(Lanes& lanes, int l, Trace (&traces)[N], int& waiting) {
  lanes.active -= lanes.trace[l] != nullptr;
  lanes.trace[l] = nullptr;
  lanes.v.live = _mm256_andnot_pd(laneMask(l), lanes.v.live);
  for (; waiting < N && !lanes.trace[l]; ++waiting)
    if (!traces[waiting].done) lanes.trace[l] = &traces[waiting];
  if (!lanes.trace[l]) return;
  ++lanes.active;
  loadLane(lanes.v, l, *lanes.trace[l]);
}

// The lanes in `homogeneous` and `limited` (movemasks) end: their results, and new traces.
template <int N>
CTVDB_AVX2_FN void endLanes(Lanes& lanes, int homogeneous, int limited, __m256d value, Trace (&traces)[N], int& waiting) {
  alignas(32) double at[4], best[4];
  _mm256_store_pd(at, value);
  _mm256_store_pd(best, lanes.v.bestValue);
  for (int l = 0; l < 4; ++l) {
    if (homogeneous >> l & 1) {
      lanes.trace[l]->endHomogeneous(at[l]);
    } else if (limited >> l & 1) {
      lanes.trace[l]->bestValue = best[l];
      lanes.trace[l]->endLimited();
    } else {
      continue;
    }
    refillLane(lanes, l, traces, waiting);
  }
}

// The samples of the lanes in `missing` (a movemask) from the scalar fallback.
template <typename Fallback>
CTVDB_AVX2_FN void fallBack(int missing, const __m256d (&p)[3], const Fallback& fallback, LaneSample& x) {
  alignas(32) double q[3][4];
  for (int a = 0; a < 3; ++a) _mm256_store_pd(q[a], p[a]);
  for (int l = 0; l < 4; ++l) {
    if (!(missing >> l & 1)) continue;
    const double at[3] = {q[0][l], q[1][l], q[2][l]};
    const TrilinearSample t = fallback(at);
    x.value = setLane(x.value, l, t.value);
    for (int a = 0; a < 3; ++a) x.gradient[a] = setLane(x.gradient[a], l, t.gradient[a]);
    x.magnitude2 = setLane(x.magnitude2, l, t.magnitude2);
  }
}

// Tracer::settle and atLimit in each lane that moved: the movemasks of the lanes that end
// homogeneous, and limited (those that did not move among them).
CTVDB_AVX2_FN void settleLanes(LaneVectors& s, const TraceConstants& c, __m256d moved, const __m256d (&next)[3],
                               const LaneSample& x, int& homogeneous, int& limited) {
  const __m256d homog = _mm256_or_pd(_mm256_cmp_pd(x.magnitude2, _mm256_set1_pd(c.threshold2), _CMP_LT_OQ),
                                     _mm256_cmp_pd(x.magnitude2, _mm256_setzero_pd(), _CMP_EQ_OQ));
  const __m256d goesOn = _mm256_andnot_pd(homog, moved);
  const __m256d better = _mm256_and_pd(goesOn, _mm256_cmp_pd(x.magnitude2, s.bestMag2, _CMP_LT_OQ));
  s.bestMag2 = _mm256_blendv_pd(s.bestMag2, x.magnitude2, better);
  s.bestValue = _mm256_blendv_pd(s.bestValue, x.value, better);
  for (int a = 0; a < 3; ++a) {
    s.pos[a] = _mm256_blendv_pd(s.pos[a], next[a], goesOn);
    s.g[a] = _mm256_blendv_pd(s.g[a], x.gradient[a], goesOn);
  }
  s.steps = _mm256_add_pd(s.steps, _mm256_and_pd(goesOn, _mm256_set1_pd(1.0)));
  const __m256d atLimit = _mm256_and_pd(goesOn, _mm256_cmp_pd(s.steps, _mm256_set1_pd(c.maxSteps), _CMP_GE_OQ));
  homogeneous = _mm256_movemask_pd(_mm256_and_pd(moved, homog));
  limited = _mm256_movemask_pd(_mm256_or_pd(_mm256_andnot_pd(moved, s.live), atLimit));
}

// Tracer::run in vectors: steps the traces until each has ended, the next waiting trace taking
// an ended one's lane. kGroups groups of four lanes step side by side, each phase (advance,
// sample, settle) for every group in turn, so that the core overlaps the groups' long chains of
// dependent steps. `fallback(p)` gives the TrilinearSample at a position the window does not hold.
template <int N, typename TreeT, typename Fallback>
__attribute__((target("avx2"))) void runLanesAvx2(Trace (&traces)[N], const SampleWindow<TreeT>& window,
                                                   const TraceConstants& c, const Fallback& fallback) {
  constexpr int kGroups = 3;
  Lanes lanes[kGroups];
  int waiting = 0;
  for (Lanes& g : lanes) {
    LaneVectors& s = g.v;
    for (int a = 0; a < 3; ++a) s.pos[a] = s.g[a] = _mm256_setzero_pd();
    s.bestMag2 = s.bestValue = s.sign = s.steps = s.live = _mm256_setzero_pd();
    for (int l = 0; l < 4; ++l) refillLane(g, l, traces, waiting);
  }
  auto active = [&] {
    int n = 0;
    for (const Lanes& g : lanes) n += g.active;
    return n;
  };
  while (active() > 0) {
    __m256d next[kGroups][3], moved[kGroups], held[kGroups];
    LaneSample x[kGroups];
#pragma GCC unroll 4
    for (int g = 0; g < kGroups; ++g) moved[g] = advanceLanes(lanes[g].v, c, next[g]);
#pragma GCC unroll 4
    for (int g = 0; g < kGroups; ++g) held[g] = sampleLanes(window, c.scale, next[g], x[g]);
#pragma GCC unroll 4
    for (int g = 0; g < kGroups; ++g) {
      if (const int missing = _mm256_movemask_pd(_mm256_andnot_pd(held[g], moved[g])))
        fallBack(missing, next[g], fallback, x[g]);
      int homogeneous = 0, limited = 0;
      settleLanes(lanes[g].v, c, moved[g], next[g], x[g], homogeneous, limited);
      if (homogeneous | limited) endLanes(lanes[g], homogeneous, limited, x[g].value, traces, waiting);
    }
  }
}

#undef CTVDB_AVX2_FN
#else
inline bool lhLanesAvx2() { return false; }
#endif  // CTVDB_LH_AVX2

}  // namespace ctvdb::sparse::lh_detail
