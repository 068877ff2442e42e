// CTVDB_AVX2_CLONES before a hot loop's function: GCC and Clang compile it twice, for the x86-64
// baseline and for AVX2 (without FMA, so every product and sum rounds as in the baseline and the
// results are the same bits), and pick one at load time from the CPU (an ifunc). Elsewhere it is
// nothing. The build targets the baseline, so the binary runs on any x86-64.
#pragma once

#if defined(__x86_64__) && defined(__gnu_linux__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(CTVDB_NO_CLONES)
#define CTVDB_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CTVDB_AVX2_CLONES
#endif
