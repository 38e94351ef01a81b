#pragma once
// The contact force term: Luding's law over every touching pair of the neighbour list.
//
// Opt-in pair record: with set_record_pairs(true), every evaluation also stores each touching
// pair's force (engine/observers/pair_forces.hpp), so the stress observers get the contact
// virial without recomputing a force. The loop is compiled twice (a template on the flag,
// chosen once per evaluation), so the default, non-recording loop is the plain one and pays
// nothing; the forces are bit-identical either way (tests/unit/test_band_observer.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/contact_luding.hpp"
#include "engine/force_term.hpp"
#include "engine/observers/pair_forces.hpp"

namespace densus {

class ContactForces final : public ForceTerm {
 public:
  explicit ContactForces(const LudingParams& params);
  std::string_view name() const override { return "contacts"; }
  double accumulate(Scene& s) override;

  const LudingParams& params() const { return params_; }
  /// Counts from the last evaluation: touching pairs, of which sliding, of which bulk-bulk.
  std::size_t contacts = 0, sliding = 0, bulk_contacts = 0;
  /// Largest overlap seen in the last evaluation, relative to the smaller diameter.
  double max_relative_overlap = 0.0;

  /// Records every touching pair's force from the next evaluation on (off by default). A run
  /// may switch it on only for the step before a stress sample.
  void set_record_pairs(bool on) { record_pairs_ = on; }
  bool records_pairs() const { return record_pairs_; }
  /// True if the last evaluation recorded its pairs.
  bool has_pairs() const { return pairs_recorded_; }
  /// The touching pairs of the last evaluation; throws std::logic_error if it did not record.
  const PairForces& pairs() const;

 private:
  template <bool Record>
  double evaluate(Scene& s);

  LudingParams params_;
  bool record_pairs_ = false, pairs_recorded_ = false;
  PairForces pairs_;
  std::vector<std::uint32_t> touching_;  ///< scratch: the touching pairs of an evaluation
};

}  // namespace densus

namespace densus {
/// Elastic energy stored in the contacts: sum of kn delta^2/2 + kt xi^2/2 over touching pairs.
double contact_elastic_energy(const Scene& s, const LudingParams& c);
}  // namespace densus
