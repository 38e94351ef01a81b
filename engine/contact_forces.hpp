#pragma once
// The contact force term: Luding's law over every touching pair of the neighbour list.
//
// Opt-in pair record: with set_record_pairs(true), every evaluation also stores each touching
// pair's force (engine/observers/pair_forces.hpp), so the stress observers get the contact
// virial without recomputing a force. The loop is compiled twice (a template on the flag,
// chosen once per evaluation), so the default, non-recording loop is the plain one and pays
// nothing; the forces are bit-identical either way (tests/unit/test_band_observer.cpp).
//
// Threads (engine/threads.hpp; set_threads, which StepPipeline calls): the pair list, grouped
// by first grain, is cut into `count` chunks of whole rows with about equal numbers of pairs;
// chunk c holds the rows of the grains [g_c, g_c+1) and owns their forces. Each chunk runs the
// serial kernel, adding directly into s.forces for every i and every j < g_c+1 (j > i, and the
// spatial sort keeps most j near i). The force on a j beyond (a wall grain, a pair across the
// periodic seam or the cut) is kept in the chunk's list of far forces, which the owner of j adds
// afterwards, chunks in order. Sums across chunks (power, counts) are taken in chunk order. So
// a given count repeats its forces bit for bit, one thread is exactly the serial loop, and
// counts differ by the round-off of the order of the sums on the grains with far forces; the
// springs, counts and pair record are the same with any count (tests/unit/test_threads.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/contact_luding.hpp"
#include "engine/force_term.hpp"
#include "engine/observers/pair_forces.hpp"
#include "engine/threads.hpp"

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

  /// Threads of the evaluation (StepPipeline::add and set_threads pass the pipeline's).
  void set_threads(const Threads& t) { threads_ = t; }
  const Threads& threads() const { return threads_; }

 private:
  /// What an evaluation of part of the pair list counts besides its forces.
  struct Tally {
    double power = 0.0, worst = 0.0;
    std::size_t contacts = 0, sliding = 0, bulk = 0;
  };
  /// A force on a grain beyond its chunk's own, for the grain's owner to add.
  struct FarForce {
    std::uint32_t j;
    double fx, fy, torque;
  };
  /// Where the kernel adds its forces: into (fx, fy, torque), but with Split the force on a
  /// grain j >= own_end goes into *far.
  struct Out {
    double *fx, *fy, *torque;
    std::size_t own_end = 0;
    std::vector<FarForce>* far = nullptr;
  };
  /// The part of a threaded evaluation that a chunk keeps apart; a cache line of its own, as
  /// its vectors grow while the chunk runs.
  struct alignas(64) Chunk {
    std::vector<FarForce> far;  ///< in pair order
    PairForces pairs;           ///< its pair record (chunk 0 records into pairs_ directly)
    Tally tally;
  };

  /// The law's output for each touching pair of an evaluation, in touching order (pass 2a of
  /// evaluate_pairs writes it, pass 2b adds it to the grains).
  struct Batch {
    std::vector<double> fx, fy, torque_i, torque_j, power, xi, sliding, overlap;
    void resize(std::size_t n);
  };
  struct BatchOut {
    double *fx, *fy, *torque_i, *torque_j, *power, *xi, *sliding, *overlap;
  };

  template <bool Record>
  double evaluate(Scene& s);
  template <bool Record, bool Split>
  static Tally evaluate_pairs(Scene& s, LudingParams c, std::size_t k_begin, std::size_t k_end,
                              std::uint32_t* touching, BatchOut batch, Out out,
                              PairForces* record);

  LudingParams params_;
  Threads threads_;
  bool record_pairs_ = false, pairs_recorded_ = false;
  PairForces pairs_;
  std::vector<std::uint32_t> touching_;  ///< scratch: the touching pairs of an evaluation
  Batch batch_;                          ///< scratch: their law's output
  std::vector<Chunk> chunks_;            ///< scratch of a threaded evaluation
};

}  // namespace densus

namespace densus {
/// Elastic energy stored in the contacts: sum of kn delta^2/2 + kt xi^2/2 over touching pairs.
double contact_elastic_energy(const Scene& s, const LudingParams& c);
}  // namespace densus
