#pragma once
// Pass 1 of the contact kernel (contact_forces.cpp): which pairs of the neighbour list touch.
//
// Over the listed pairs [k_begin, k_end): the index of every touching pair, in order, into
// touching[0, count); the spring of every open pair forgotten (history = +0 on the bits); and
// the sum of xi^2 of the springs forgotten here, in pair order (their energy kt xi^2/2 is
// dissipated). A pair touches when !(dx^2 + dy^2 >= (r_i + r_j)^2), with (r_i + r_j)^2 the
// pair's reach_squared[k] (NeighbourList::reach_squared): a NaN counts as touching, so that
// the law sees it and the guard stops the run.
//
// Two versions, with the same outputs bit for bit (tests/unit/test_touching_pairs.cpp): the
// scalar loop, branch-free, and on CPUs with AVX-512 eight pairs at a time (the second grains'
// positions gathered, the first grains' loaded from the eight consecutive grains they usually
// lie in and permuted, a compress-store of the touching indices). GCC does not vectorise the
// compaction itself. The sum of xi^2 adds, in both, the same nonzero terms in the same order.
// The pass is load-bound: the reach is loaded per pair, not two radii gathered (-9 % of a dry
// step), and the load and permutation of the first grains replace two gathers (-7 to -11 %).
#include <cstddef>
#include <cstdint>

namespace densus::detail {

struct TouchingPairs {
  std::size_t count = 0;  ///< touching pairs
  double released = 0.0;  ///< sum of xi^2 of the springs forgotten
};

/// The pairs' grains are first[k], second[k]; positions x, y of the grains; reach_squared[k]
/// of the pairs; lx the period along x. Uses the AVX-512 version when the CPU has it.
TouchingPairs find_touching(std::size_t k_begin, std::size_t k_end,
                            const std::uint32_t* __restrict first,
                            const std::uint32_t* __restrict second, const double* __restrict x,
                            const double* __restrict y, const double* __restrict reach_squared,
                            double lx, double* __restrict history,
                            std::uint32_t* __restrict touching);

/// The scalar version.
TouchingPairs find_touching_scalar(std::size_t k_begin, std::size_t k_end,
                                   const std::uint32_t* __restrict first,
                                   const std::uint32_t* __restrict second,
                                   const double* __restrict x, const double* __restrict y,
                                   const double* __restrict reach_squared, double lx,
                                   double* __restrict history,
                                   std::uint32_t* __restrict touching);

/// True when this build has the AVX-512 version and the CPU can run it.
bool touching_avx512_available();
/// The AVX-512 version; call only when touching_avx512_available().
TouchingPairs find_touching_avx512(std::size_t k_begin, std::size_t k_end,
                                   const std::uint32_t* __restrict first,
                                   const std::uint32_t* __restrict second,
                                   const double* __restrict x, const double* __restrict y,
                                   const double* __restrict reach_squared, double lx,
                                   double* __restrict history,
                                   std::uint32_t* __restrict touching);

}  // namespace densus::detail
