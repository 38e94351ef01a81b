#include "engine/touching_pairs.hpp"

#include <bit>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define DENSUS_TOUCHING_AVX512 1
#include <immintrin.h>
#endif

namespace densus::detail {

namespace {
/// Pair k of pass 1, branch-free: its index goes into touching[count] whether it touches or
/// not, and count moves on if it does.
[[gnu::always_inline]] inline void one_pair(std::size_t k, const std::uint32_t* __restrict first,
                                            const std::uint32_t* __restrict second,
                                            const double* __restrict x,
                                            const double* __restrict y,
                                            const double* __restrict reach_squared, double lx,
                                            double* __restrict history,
                                            std::uint32_t* __restrict touching,
                                            std::size_t& count, double& released) {
  const double half = 0.5 * lx;
  const std::uint32_t i = first[k], j = second[k];
  const double d = x[i] - x[j];
  // Box::wrap_dx; GCC branches here, and a select would cost more than the rare mispredicted
  // pair straddling the seam (measured).
  const double dx = d > half ? d - lx : (d < -half ? d + lx : d);
  const double dy = y[i] - y[j];
  const bool touch = !(dx * dx + dy * dy >= reach_squared[k]);  // a NaN counts as touching
  touching[count] = static_cast<std::uint32_t>(k);
  count += touch;
  // history[k] = touch ? history[k] : 0 on the bits, so that an open spring is +0 exactly
  const std::uint64_t keep = -static_cast<std::uint64_t>(touch);
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(history[k]);
  history[k] = std::bit_cast<double>(bits & keep);
  const double gone = std::bit_cast<double>(bits & ~keep);
  released += gone * gone;
}
}  // namespace

TouchingPairs find_touching_scalar(std::size_t k_begin, std::size_t k_end,
                                   const std::uint32_t* __restrict first,
                                   const std::uint32_t* __restrict second,
                                   const double* __restrict x, const double* __restrict y,
                                   const double* __restrict reach_squared, double lx,
                                   double* __restrict history,
                                   std::uint32_t* __restrict touching) {
  TouchingPairs out;
  for (std::size_t k = k_begin; k < k_end; ++k)
    one_pair(k, first, second, x, y, reach_squared, lx, history, touching, out.count,
             out.released);
  return out;
}

#ifdef DENSUS_TOUCHING_AVX512
bool touching_avx512_available() {
  static const bool available =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return available;
}

namespace {
/// x[index] of eight pairs. (The masked form: GCC 12 warns of an uninitialised source in the
/// plain _mm512_i32gather_pd.)
__attribute__((target("avx512f,avx512vl"))) inline __m512d gather(__m256i index,
                                                                  const double* x) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, index, x, 8);
}
}  // namespace

// The scalar arithmetic lane by lane: the same IEEE operations (the build has no contraction
// into FMA), the same selects, and xi^2 added for the forgotten springs in pair order (a
// kept or zero spring adds +0 in the scalar loop, which leaves the sum's bits unchanged).
__attribute__((target("avx512f,avx512vl"))) TouchingPairs find_touching_avx512(
    std::size_t k_begin, std::size_t k_end, const std::uint32_t* __restrict first,
    const std::uint32_t* __restrict second, const double* __restrict x,
    const double* __restrict y, const double* __restrict reach_squared, double lx,
    double* __restrict history, std::uint32_t* __restrict touching) {
  const __m512d half = _mm512_set1_pd(0.5 * lx), minus_half = _mm512_set1_pd(-(0.5 * lx));
  const __m512d period = _mm512_set1_pd(lx), zero = _mm512_setzero_pd();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  TouchingPairs out;
  std::size_t k = k_begin;
  for (; k + 8 <= k_end; k += 8) {
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(first + k));
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(second + k));
    // The first grains of eight pairs: the list is sorted by first grain, so they usually lie
    // within eight grains from the first one (~2 pairs a row): then one load and a permutation
    // instead of a gather. Every lane is checked to lie in [first[k], first[k + 7]], which the
    // masked load reads (a range out of order takes the gathers).
    __m512d x_i, y_i;
    const std::uint32_t i0 = first[k], span = first[k + 7] - i0;
    const __m256i rel = _mm256_sub_epi32(i, _mm256_set1_epi32(static_cast<int>(i0)));
    if (span < 8 &&
        _mm256_cmple_epu32_mask(rel, _mm256_set1_epi32(static_cast<int>(span))) == 0xff) {
      const __mmask8 lanes = static_cast<__mmask8>((2u << span) - 1u);  // grains i0..i0+span
      // (The zero-masked forms: GCC 12 warns of an undefined source in the plain ones.)
      const __m512i at = _mm512_maskz_cvtepu32_epi64(0xff, rel);
      x_i = _mm512_maskz_permutexvar_pd(0xff, at, _mm512_maskz_loadu_pd(lanes, x + i0));
      y_i = _mm512_maskz_permutexvar_pd(0xff, at, _mm512_maskz_loadu_pd(lanes, y + i0));
    } else {
      x_i = gather(i, x);
      y_i = gather(i, y);
    }
    const __m512d d = _mm512_sub_pd(x_i, gather(j, x));
    const __mmask8 above = _mm512_cmp_pd_mask(d, half, _CMP_GT_OQ);
    const __mmask8 below = _mm512_cmp_pd_mask(d, minus_half, _CMP_LT_OQ);
    const __m512d dx =
        _mm512_mask_add_pd(_mm512_mask_sub_pd(d, above, d, period), below, d, period);
    const __m512d dy = _mm512_sub_pd(y_i, gather(j, y));
    const __m512d dist2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __mmask8 touch =
        _mm512_cmp_pd_mask(dist2, _mm512_loadu_pd(reach_squared + k), _CMP_NGE_UQ);
    const __m512d xi = _mm512_loadu_pd(history + k);
    _mm512_storeu_pd(history + k, _mm512_maskz_mov_pd(touch, xi));
    unsigned gone = ~touch & _mm512_cmp_pd_mask(xi, zero, _CMP_NEQ_UQ) & 0xffu;
    if (gone) {  // rare: a contact opened
      alignas(64) double old[8];
      _mm512_store_pd(old, xi);
      for (; gone; gone &= gone - 1) {
        const double g = old[std::countr_zero(gone)];
        out.released += g * g;
      }
    }
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane);
    _mm256_mask_compressstoreu_epi32(touching + out.count, touch, index);
    out.count += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(touch)));
  }
  for (; k < k_end; ++k)
    one_pair(k, first, second, x, y, reach_squared, lx, history, touching, out.count,
             out.released);
  return out;
}
#else
bool touching_avx512_available() { return false; }
TouchingPairs find_touching_avx512(std::size_t k_begin, std::size_t k_end,
                                   const std::uint32_t* __restrict first,
                                   const std::uint32_t* __restrict second,
                                   const double* __restrict x, const double* __restrict y,
                                   const double* __restrict reach_squared, double lx,
                                   double* __restrict history,
                                   std::uint32_t* __restrict touching) {
  return find_touching_scalar(k_begin, k_end, first, second, x, y, reach_squared, lx, history,
                              touching);
}
#endif

TouchingPairs find_touching(std::size_t k_begin, std::size_t k_end,
                            const std::uint32_t* __restrict first,
                            const std::uint32_t* __restrict second, const double* __restrict x,
                            const double* __restrict y,
                            const double* __restrict reach_squared, double lx,
                            double* __restrict history, std::uint32_t* __restrict touching) {
  if (touching_avx512_available())
    return find_touching_avx512(k_begin, k_end, first, second, x, y, reach_squared, lx, history,
                                touching);
  return find_touching_scalar(k_begin, k_end, first, second, x, y, reach_squared, lx, history,
                              touching);
}

}  // namespace densus::detail
