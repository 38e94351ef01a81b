#pragma once
// The record a pairwise force term hands to the stress observers: for every pair that
// interacted at the term's last evaluation, the two grains and the force on the first.
//
// ContactForces fills one when asked (ContactForces::set_record_pairs). A future pairwise term
// (lubrication) fills its own and passes it to BandObserver::sample as an extra part, so the
// particle stress gets that part without recomputing any force.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace densus {

struct PairForces {
  std::vector<std::uint32_t> i, j;  ///< the pair; positions are the scene's at evaluation
  std::vector<double> fx, fy;       ///< force on i (j receives the opposite) [P d]
  std::vector<std::uint8_t> sliding;  ///< 1 if the contact slid (Coulomb limit); may be empty

  std::size_t size() const { return i.size(); }
  void clear() {
    i.clear();
    j.clear();
    fx.clear();
    fy.clear();
    sliding.clear();
  }
};

}  // namespace densus
