#pragma once
// J4D_VECTOR_CLONES before a function that is one plain loop over arrays (rows of rays, square
// roots): GCC builds it once for AVX-512, once for AVX2 and once for the baseline (SSE2), and the
// loader picks the widest the machine has (target_clones, through an ifunc). The library is built
// without contraction (-ffp-contract=off), and +, *, / and sqrt round the same way at every
// width, so every clone gives the same bits.
//
// Not with clang (clang 14 leaves callers in other files referring to a symbol it never defines:
// the fuzz build did not link) and not under ThreadSanitizer (the ifunc resolver runs before the
// TSan runtime is up and the process crashes at start-up). Those builds get the baseline loop.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define J4D_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define J4D_VECTOR_CLONES
#endif
