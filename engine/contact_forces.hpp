#pragma once
// The contact force term: Luding's law over every touching pair of the neighbour list.
#include <cstddef>

#include "engine/contact_luding.hpp"
#include "engine/force_term.hpp"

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

 private:
  LudingParams params_;
};

}  // namespace densus

namespace densus {
/// Elastic energy stored in the contacts: sum of kn delta^2/2 + kt xi^2/2 over touching pairs.
double contact_elastic_energy(const Scene& s, const LudingParams& c);
}  // namespace densus
