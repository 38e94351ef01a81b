// Checkpoint, restart and continuation (engine/run.hpp): an interrupted run resumed from its
// checkpoint gives a bit-identical result; a continued point records where it started.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/h5.hpp"
#include "engine/run.hpp"

using namespace densus;

namespace {
RunParams small_point(const std::string& name) {
  RunParams p;
  p.n_grains = 60;
  p.band_margin = 2.0;  // a small cell: gap ~ 8 d
  p.inertial_number = 0.1;
  p.strain = 0.4;
  p.sample_strain = 0.01;
  p.check_strain = 0.1;
  p.seed = 3;
  const auto dir = std::filesystem::temp_directory_path() / "densus_test_restart";
  std::filesystem::create_directories(dir);
  p.output = (dir / (name + ".h5")).string();
  std::filesystem::remove(p.output);
  std::filesystem::remove(checkpoint_path(p));
  return p;
}
}  // namespace

TEST(Restart, InterruptedRunResumesBitIdentically) {
  const RunParams a = small_point("uninterrupted");
  run_point(a);
  RunParams b = small_point("interrupted");
  b.checkpoint_seconds = 1e-9;  // a checkpoint at every sample
  int calls = 0;
  RunHooks stop_early;
  stop_early.should_stop = [&] { return ++calls == 17; };
  EXPECT_EQ(run_point(b, "", stop_early).status, "interrupted");
  EXPECT_FALSE(std::filesystem::exists(b.output));
  ASSERT_TRUE(std::filesystem::exists(checkpoint_path(b)));
  const RunReport resumed = run_point(b);
  EXPECT_EQ(resumed.started_from, "checkpoint");
  EXPECT_FALSE(std::filesystem::exists(checkpoint_path(b)));

  H5Reader ra(a.output), rb(b.output);
  for (const std::string& name : ra.children("timeseries"))
    EXPECT_EQ(ra.dataset_doubles("timeseries/" + name), rb.dataset_doubles("timeseries/" + name))
        << name;
  for (const std::string& name : ra.children("summary")) {
    EXPECT_EQ(ra.attr_double("summary/" + name, "mean"), rb.attr_double("summary/" + name, "mean"));
    EXPECT_EQ(ra.attr_double("summary/" + name, "stderr"),
              rb.attr_double("summary/" + name, "stderr"));
  }
}

namespace {
/// Bit for bit (a NaN, e.g. mu_wall before the walls touch, equals itself).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Runs `p` uninterrupted into `reference`, then `p` stopped after `stop_at` samples and
/// resumed from its checkpoint; returns what differs between the two results, bit for bit.
std::vector<std::string> resumed_differences(const RunParams& reference, RunParams p,
                                             int stop_at) {
  p.checkpoint_seconds = 1e-9;
  int samples = 0;  // counted by the progress hook: should_stop is also polled in preparation
  RunHooks stop;
  stop.progress = [&](double, double) { ++samples; };
  stop.should_stop = [&] { return samples >= stop_at; };
  EXPECT_EQ(run_point(p, "", stop).status, "interrupted");
  EXPECT_EQ(run_point(p).started_from, "checkpoint");
  std::vector<std::string> out;
  H5Reader ra(reference.output), rb(p.output);
  for (const std::string group : {"timeseries", "profiles"})
    for (const std::string& name : ra.children(group))
      if (!same_bits(ra.dataset_doubles(group + "/" + name),
                     rb.dataset_doubles(group + "/" + name)))
        out.push_back(group + "/" + name);
  for (const std::string& name : ra.children("summary"))
    if (ra.attr_double("summary/" + name, "mean") != rb.attr_double("summary/" + name, "mean"))
      out.push_back("summary/" + name);
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
}  // namespace

// Found by test_interruptions.cpp (issue 9): the band observer fixes its number of profile
// bins, round(H/d), at its first sample. A resume that recomputed it where the gap had dilated
// into another bin count indexed the restored profile blocks out of bounds (a heap overflow).
// The checkpoint now keeps the count. Here the gap grows from 8.97 d (9 bins) to ~10 d; the
// run is stopped past 9.5 d.
TEST(Restart, ResumesBitIdenticallyAfterTheGapChangedItsBinCount) {
  RunParams a = small_point("bins_reference");
  a.inertial_number = 0.15;
  a.seed = 4;
  a.strain = 1.0;
  run_point(a);
  H5Reader h5(a.output);
  const auto bins = static_cast<long>(h5.dataset_doubles("profiles/phi").size());
  const std::vector<double> gap = h5.dataset_doubles("timeseries/gap");
  int stop_at = 0;  // the first sample clearly in another bin count
  for (std::size_t k = 0; k < gap.size() && !stop_at; ++k)
    if (std::abs(gap[k] - (bins + 0.5)) > 0.05 && std::lround(gap[k]) != bins)
      stop_at = static_cast<int>(k) + 1;
  ASSERT_GT(stop_at, 0) << "the gap stayed within " << bins << " bins: no test";
  RunParams b = a;
  b.output = small_point("bins_resumed").output;
  const auto diff = resumed_differences(a, b, stop_at);
  EXPECT_TRUE(diff.empty()) << joined(diff);
}

// A wet point resumes bit for bit: the checkpoint carries the fluid coupling's state (the
// profile's memory and pending deposits, phi(y), the c_i and their refresh clock, and the
// closing kick's held deposits, which exist between steps when a step does not end in a solve).
TEST(Restart, WetPointResumesBitIdentically) {
  for (const std::int64_t every : {1, 5}) {  // at 5 the resumed checkpoint holds deposits
    RunParams a = small_point("wet_reference");
    a.I_over_J = 10;
    a.aspect = 1.2;
    a.seed = 5;
    a.profile_every = every;
    a.profile_memory = every == 1 ? 1 : 3;  // (a checkpoint that drops them fails, tried)
    run_point(a);
    RunParams b = a;
    b.output = small_point("wet_resumed").output;
    const auto diff = resumed_differences(a, b, 17);
    EXPECT_TRUE(diff.empty()) << "profile_every " << every << ": " << joined(diff);
  }
}

TEST(Restart, ContinuationStartsFromAnotherPointsFinalState) {
  const RunParams a = small_point("first");
  run_point(a);
  ASSERT_TRUE(std::filesystem::exists(state_path(a)));
  RunParams c = small_point("continued");
  c.inertial_number = 0.05;
  c.start_from = state_path(a);
  const RunReport r = run_point(c);
  EXPECT_EQ(r.started_from, state_path(a));
  H5Reader h5(c.output);
  EXPECT_EQ(h5.attr_string("/", "started_from"), state_path(a));
  EXPECT_EQ(h5.attr_string("parameters", "start_from"), state_path(a));
  // The continued run sheared at its own rate from the start.
  const auto strain = h5.dataset_doubles("timeseries/strain");
  ASSERT_FALSE(strain.empty());
}

TEST(Restart, ContinuationRefusesAStateOfAnotherSize) {
  const RunParams a = small_point("size_a");
  run_point(a);
  RunParams c = small_point("size_c");
  c.n_grains = 61;
  c.start_from = state_path(a);
  EXPECT_THROW(run_point(c), std::invalid_argument);
}

// A stop during the free dilation (the preparation of a wet point, which can take many minutes
// at small I) checkpoints it; the resumed point goes on with it and ends bit for bit as an
// uninterrupted one, held fluid deposits included (profile_every 5).
TEST(Restart, StopDuringTheFreeDilationResumesBitIdentically) {
  for (const std::int64_t every : {1, 5}) {
    RunParams a = small_point("dilation_reference");
    a.I_over_J = 10;  // wet: the run first shears with free dilation (dilation_strain)
    a.dilation_strain = 0.2;
    a.profile_every = every;
    a.profile_memory = every == 1 ? 1 : 3;
    run_point(a);
    RunParams b = a;
    b.output = small_point("dilation_resumed").output;
    const auto diff = resumed_differences(a, b, 0);  // stops at the dilation's first poll
    EXPECT_TRUE(diff.empty()) << "profile_every " << every << ": " << joined(diff);
  }
}
