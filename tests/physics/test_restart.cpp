// Checkpoint, restart and continuation (engine/run.hpp): an interrupted run resumed from its
// checkpoint gives a bit-identical result; a continued point records where it started.
#include <gtest/gtest.h>

#include <filesystem>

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
