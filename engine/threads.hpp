#pragma once
// Threads of a step (issue #8): opt-in, one thread unless asked (the run parameter `threads`),
// and then the step is the serial code: no OpenMP region is entered. More threads are used only
// for systems of at least min_particles particles: a smaller dry step (< ~0.25 ms) is too short
// to pay for the threads' 4 joins a step, each waiting for the slowest thread (to re-measure on
// a quiet machine: densus_bench --threaded-sizes=4000,16000). Give threads only idle cores.
//
// Determinism: every threaded loop is cut into `count` fixed chunks (chunk_begin), whatever
// team OpenMP actually gives, and anything summed across chunks is summed in chunk order. So a
// given count repeats its trajectory bit for bit; two counts differ by the round-off of that
// order (ContactForces), and then as any two chaotic trajectories do.
#include <cstddef>

namespace densus {

struct Threads {
  int count = 1;  ///< 1: serial
  /// Smaller systems stay serial (particles, wall grains included).
  std::size_t min_particles = 16000;
  /// The threads for a system of n particles.
  int for_particles(std::size_t n) const { return count > 1 && n >= min_particles ? count : 1; }
};

/// Start of chunk c of [0, n) cut into `chunks` fixed pieces (chunk `chunks` starts at n).
inline std::size_t chunk_begin(std::size_t n, int chunks, int c) {
  return c >= chunks ? n : n / static_cast<std::size_t>(chunks) * static_cast<std::size_t>(c);
}

/// Runs body(begin, end) on the `chunks` fixed pieces of [0, n) (chunk_begin), in parallel when
/// there are several; one chunk is the plain call body(0, n), outside any OpenMP region (even an
/// `if (false)` region calls GOMP_parallel: measured at ~40 % of a 200-grain step).
template <class Body>
void for_chunks(std::size_t n, int chunks, const Body& body) {
  if (chunks <= 1) return body(std::size_t{0}, n);
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
  for (int c = 0; c < chunks; ++c) body(chunk_begin(n, chunks, c), chunk_begin(n, chunks, c + 1));
}

}  // namespace densus
