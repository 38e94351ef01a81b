// Threads (issue #8, integrator.hpp and contact_forces.hpp): small cells with the size threshold
// set to 0, so that every step takes the threaded path.
//   - one thread is the serial path, and a count below its size threshold too: bit-identical;
//   - 2 and 3 threads give the 1-thread forces to round-off, and the same springs, contact
//     counts, overlap and pair record exactly; a threaded list build is the serial list;
//   - a given count repeats its trajectory bit for bit, with or without the pair record;
//   - with threads, the energy ledger of a sheared cell and Newton's third law still hold;
//   - the run parameter `threads` (default 1) reaches the step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "engine/io/parameters.hpp"
#include "engine/preparation.hpp"
#include "engine/rng.hpp"
#include "tests/support/free_grains.hpp"
#include "tests/support/momentum_balance.hpp"
#include "tests/support/shear_cell.hpp"

using namespace densus;

namespace {

Threads threads(int count) {
  Threads t;
  t.count = count;
  t.min_particles = 0;  // threaded whatever the size
  return t;
}

scenes::ShearCellSpec spec() {
  scenes::ShearCellSpec s;
  s.shear_rate = 0.1;
  return s;
}

/// The jammed cell of 200 grains of spec(), compressed once for all the tests.
const Scene& jammed_cell() {
  static const Scene s = scenes::ShearCell::jammed(spec());
  return s;
}

/// That cell 500 steps after the start of shear at I = 0.1.
Scene sheared_cell() {
  scenes::ShearCell c(spec(), jammed_cell());
  for (int k = 0; k < 500; ++k) advance(c.s, c.pipeline);
  return c.s;
}

StepPipeline contacts_on(int count, bool record = false) {
  StepPipeline p;
  p.set_threads(threads(count));
  p.add(std::make_unique<ContactForces>(luding_from_restitution(1e4, 0.9, 0.4)));
  p.find<ContactForces>()->set_record_pairs(record);
  return p;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Every evolving array of two scenes, bit for bit.
void expect_identical(const Scene& a, const Scene& b) {
  const Particles &p = a.particles, &q = b.particles;
  EXPECT_TRUE(same_bits(p.x, q.x));
  EXPECT_TRUE(same_bits(p.y, q.y));
  EXPECT_TRUE(same_bits(p.vx, q.vx));
  EXPECT_TRUE(same_bits(p.vy, q.vy));
  EXPECT_TRUE(same_bits(p.omega, q.omega));
  EXPECT_TRUE(same_bits(a.forces.fx, b.forces.fx));
  EXPECT_TRUE(same_bits(a.forces.fy, b.forces.fy));
  EXPECT_TRUE(same_bits(a.forces.torque, b.forces.torque));
  EXPECT_TRUE(same_bits(a.neighbours.history, b.neighbours.history));
  EXPECT_EQ(a.neighbours.builds(), b.neighbours.builds());
  EXPECT_EQ(a.walls.top.y, b.walls.top.y);
  EXPECT_EQ(a.walls.top.vy, b.walls.top.vy);
}

}  // namespace

TEST(Threads, OneThreadAndSmallSystemsTakeTheSerialPath) {
  const Scene start = sheared_cell();
  Scene serial = start, one = start, small = start;
  StepPipeline ps = contacts_on(1), p1 = contacts_on(1);
  StepPipeline psmall = contacts_on(2);
  Threads t = threads(2);
  t.min_particles = start.particles.size() + 1;  // this cell is below the threshold
  psmall.set_threads(t);
  ps.set_threads(Threads{});  // the default: one thread
  for (int k = 0; k < 300; ++k) {
    advance(serial, ps);
    advance(one, p1);
    advance(small, psmall);
  }
  expect_identical(serial, one);
  expect_identical(serial, small);
  EXPECT_EQ(ps.power[0], psmall.power[0]);
}

TEST(Threads, ForcesEqualTheOneThreadForcesToRoundOff) {
  const Scene start = sheared_cell();
  Scene ref = start;
  StepPipeline pref = contacts_on(1, true);
  compute_forces(ref, pref);
  const ContactForces& cref = *pref.find<ContactForces>();
  // Tolerance: a component is a sum of z <~ 10 pair forces (contacts per grain); a thread
  // count changes only where the sum is split (chunk 0's part + the buffers'), a reordering
  // that moves it by at most ~z eps sum|terms| <= 10 * 2.2e-16 * 10 |F|max ~ 2e-14 |F|max.
  // 1e-12 |F|max is well above that and far below any error of the physics.
  double fmax = 0.0, tmax = 0.0;
  for (std::size_t i = 0; i < ref.particles.size(); ++i) {
    fmax = std::max({fmax, std::abs(ref.forces.fx[i]), std::abs(ref.forces.fy[i])});
    tmax = std::max(tmax, std::abs(ref.forces.torque[i]));
  }
  ASSERT_GT(cref.contacts, 100u);
  for (int count : {2, 3}) {
    Scene s = start;
    StepPipeline p = contacts_on(count, true);
    compute_forces(s, p);
    const ContactForces& c = *p.find<ContactForces>();
    double worst = 0.0, worst_torque = 0.0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      const double d = std::max(std::abs(s.forces.fx[i] - ref.forces.fx[i]),
                                std::abs(s.forces.fy[i] - ref.forces.fy[i]));
      worst = std::max(worst, d);
      worst_torque = std::max(worst_torque, std::abs(s.forces.torque[i] - ref.forces.torque[i]));
      differ += s.forces.fx[i] != ref.forces.fx[i] || s.forces.fy[i] != ref.forces.fy[i];
    }
    std::printf("%d threads: largest force difference %.2e of |F|max %.2e (%zu grains differ)\n",
                count, worst, fmax, differ);
    EXPECT_LE(worst, 1e-12 * fmax) << count;
    EXPECT_LE(worst_torque, 1e-12 * tmax) << count;
    EXPECT_NEAR(p.power[0], pref.power[0], 1e-12 * std::abs(pref.power[0])) << count;
    EXPECT_NEAR(s.walls.top.fy, ref.walls.top.fy, 1e-12 * std::abs(ref.walls.top.fy)) << count;
    // Per pair, nothing depends on the order of the sums: exactly the same.
    EXPECT_TRUE(same_bits(s.neighbours.history, ref.neighbours.history)) << count;
    EXPECT_EQ(c.contacts, cref.contacts);
    EXPECT_EQ(c.sliding, cref.sliding);
    EXPECT_EQ(c.bulk_contacts, cref.bulk_contacts);
    EXPECT_EQ(c.max_relative_overlap, cref.max_relative_overlap);
    EXPECT_EQ(c.pairs().i, cref.pairs().i);
    EXPECT_EQ(c.pairs().j, cref.pairs().j);
    EXPECT_TRUE(same_bits(c.pairs().fx, cref.pairs().fx));
    EXPECT_EQ(c.pairs().sliding, cref.pairs().sliding);
  }
}

TEST(Threads, ThreadedBuildIsTheSerialList) {
  // Rows built in chunks and laid end to end: the same pairs, order and carried springs.
  const Scene start = sheared_cell();
  ASSERT_GT(start.neighbours.size(), 200u);
  for (int count : {2, 3, 7}) {
    NeighbourList serial = start.neighbours, threaded = start.neighbours;
    serial.build(start.particles, start.box);
    threaded.build(start.particles, start.box, count);
    EXPECT_EQ(threaded.first, serial.first) << count;
    EXPECT_EQ(threaded.second, serial.second) << count;
    EXPECT_TRUE(same_bits(threaded.history, serial.history)) << count;
    EXPECT_TRUE(same_bits(threaded.x_built(), serial.x_built())) << count;
  }
}

TEST(Threads, SameCountRepeatsTheTrajectoryBitForBit) {
  // Two runs on 2 threads from one state, the second recording its pairs: a run repeats
  // itself bit for bit, and the record changes nothing (as with one thread). The threaded
  // tests are short: on a loaded machine each join of the threads may wait for a time slice
  // (~10 ms a step under `ctest -j2` beside other tests, 0.1 ms when idle).
  Scene start = sheared_cell();
  // A thin skin, so that the list is rebuilt (on the threads) every few tens of steps; the
  // springs of the touching pairs are carried over from the old list.
  NeighbourList thin(0.005);
  thin.first = start.neighbours.first;
  thin.second = start.neighbours.second;
  thin.history = start.neighbours.history;
  thin.build(start.particles, start.box);
  start.neighbours = thin;
  Scene a = start, b = start;
  StepPipeline pa = contacts_on(2), pb = contacts_on(2, true);
  double power_a = 0.0, power_b = 0.0;
  for (int k = 0; k < 150; ++k) {
    advance(a, pa);
    advance(b, pb);
    power_a += pa.power[0];
    power_b += pb.power[0];
  }
  std::printf("%zu rebuilds in 150 steps\n", a.neighbours.builds() - start.neighbours.builds());
  EXPECT_GT(a.neighbours.builds(), start.neighbours.builds() + 4);  // rebuilds on the way
  expect_identical(a, b);
  EXPECT_EQ(power_a, power_b);
}

TEST(Threads, EnergyLedgerOfAShearedCellStillCloses) {
  // The dry ledger of tests/support/shear_cell.hpp (walls = contacts + stored change), on 2
  // threads, within the 2 % of the hard cases (tests/physics/test_hard_cases_reference.cpp).
  scenes::ShearCell c(spec(), jammed_cell());
  c.pipeline.set_threads(threads(2));
  const scenes::LedgerWindow w = scenes::run_ledger(c, 400);
  std::printf("ledger residual %+.2e over 400 steps on 2 threads\n", w.residual());
  ASSERT_TRUE(w.finite);
  EXPECT_GT(w.injected, 0.0);
  EXPECT_LT(std::abs(w.residual()), 2e-2);
}

TEST(Threads, NewtonThirdLawAndMomentumBalance) {
  // test_integrator.cpp's cluster on 2 threads: the summed forces and torques vanish to
  // round-off, the buffers' sums included.
  scenes::expect_newton_third_law(threads(2));
}

TEST(Threads, RunParameterDefaultsToOneAndIsChecked) {
  RunParams p;
  EXPECT_EQ(p.threads, 1);
  set_param(p, "threads", "2");
  EXPECT_EQ(p.threads, 2);
  EXPECT_NO_THROW(validate(p));
  set_param(p, "threads", "0");
  EXPECT_THROW(validate(p), std::invalid_argument);
  EXPECT_FALSE(is_provenance_key("threads"));  // a count repeats its own trajectory only
}
