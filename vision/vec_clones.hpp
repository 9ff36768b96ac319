// GD_VEC_CLONES: build a function for the baseline and for AVX2 on x86-64, chosen at load time.
#pragma once

// x86-64's baseline (SSE2) cannot vectorize the loops over interleaved RGB (a stride-3 byte load needs
// SSSE3's pshufb to deinterleave) nor 32-bit multiplies and minima, so the kernels over RGB rows get an
// AVX2 clone beside the baseline one. aarch64's NEON has both in its baseline (ld3, 32-bit mul), so
// there the functions are built once.
#if defined(__x86_64__)
#define GD_VEC_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GD_VEC_CLONES
#endif
