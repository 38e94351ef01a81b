#pragma once
// DENSUS_SIMD_CLONES before a loop function: GCC compiles it for AVX-512 and AVX2 besides the
// baseline x86-64 and picks one at load time by the CPU, so that its loops vectorise wider on
// machines that have them while the binary still runs everywhere. The project builds without
// fused multiply-add contraction (-ffp-contract=off, CMakeLists.txt), so every clone computes
// the same IEEE operations in the same order: the same bits on every machine. Only loops
// without reductions across iterations (those GCC does not reorder) may use it.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define DENSUS_SIMD_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DENSUS_SIMD_CLONES
#endif
