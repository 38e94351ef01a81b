// Determinism (issue 9), through the real densus_run: the same seed and build give bit-identical
// results in two processes (summaries, time series, band series and profiles; dry and wet),
// whatever the provenance keys (output, checkpoint_seconds: a checkpoint at every sample does
// not perturb the run). Different seeds give different trajectories whose summaries agree
// within their error bars: |a - b| < 4 sqrt(e_a^2 + e_b^2) for mu and phi.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/h5.hpp"

namespace fs = std::filesystem;
using namespace densus;

namespace {

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

fs::path work_dir() {
  const fs::path d = fs::temp_directory_path() / ("densus-determinism-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

/// Runs densus_run once per argument list, two at a time (one thread each, as the runner
/// does); returns their exit statuses.
std::vector<int> run_all(const std::vector<std::vector<std::string>>& runs) {
  std::vector<int> status(runs.size(), -1);
  for (std::size_t first = 0; first < runs.size(); first += 2) {
    std::vector<pid_t> pids;
    for (std::size_t r = first; r < std::min(first + 2, runs.size()); ++r) {
      const std::string exe = (bin_dir() / "densus_run").string();
      std::vector<std::string> args = {exe};
      args.insert(args.end(), runs[r].begin(), runs[r].end());
      std::fflush(nullptr);  // or the child's freopen writes our buffered output again
      const pid_t pid = fork();
      if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        setenv("OMP_NUM_THREADS", "1", 1);
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(exe.c_str(), argv.data());
        _exit(127);
      }
      pids.push_back(pid);
    }
    for (std::size_t k = 0; k < pids.size(); ++k) {
      int s = 0;
      waitpid(pids[k], &s, 0);
      status[first + k] = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
    }
  }
  return status;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// Every summary attribute and every dataset of two results that is not bit-identical.
std::vector<std::string> differences(const std::string& a, const std::string& b) {
  std::vector<std::string> out;
  const H5Reader ra(a), rb(b);
  for (const std::string& s : ra.children("summary")) {
    const std::string g = "summary/" + s;
    for (const std::string& attr : ra.attr_names(g))
      if (bits(ra.attr_double(g, attr)) != bits(rb.attr_double(g, attr)))
        out.push_back(g + "/" + attr);
  }
  for (const char* group : {"timeseries", "band", "profiles"})
    for (const std::string& name : ra.children(group)) {
      const std::string d = std::string(group) + "/" + name;
      const std::vector<double> x = ra.dataset_doubles(d), y = rb.dataset_doubles(d);
      bool same = x.size() == y.size();
      for (std::size_t i = 0; same && i < x.size(); ++i) same = bits(x[i]) == bits(y[i]);
      if (!same) out.push_back(d);
    }
  for (const char* attr : {"dt", "lx", "beta_n"})
    if (bits(ra.attr_double("resolved", attr)) != bits(rb.attr_double("resolved", attr)))
      out.push_back(std::string("resolved/") + attr);
  return out;
}

struct Estimate {
  double mean, stderr_;
  std::int64_t n_blocks;
};
Estimate summary(const std::string& file, const std::string& name) {
  const H5Reader h5(file);
  const std::string g = "summary/" + name;
  return {h5.attr_double(g, "mean"), h5.attr_double(g, "stderr"), h5.attr_int64(g, "n_blocks")};
}

}  // namespace

TEST(Determinism, SameSeedAndBuildGiveBitIdenticalResults) {
  const fs::path dir = work_dir();
  const std::vector<std::string> cell = {"n_grains=60", "band_margin=2", "strain=0.4",
                                         "sample_strain=0.01", "seed=3"};
  struct Case {
    std::string name, I_over_J;
  };
  const std::vector<Case> cases = {{"dry", "0"}, {"wet", "10"}};
  std::vector<std::vector<std::string>> runs;
  for (const Case& c : cases)
    for (const char* copy : {"a", "b"}) {
      std::vector<std::string> args = cell;
      args.push_back("I_over_J=" + c.I_over_J);
      args.push_back("inertial_number=0.1");
      args.push_back("output=" + (dir / (c.name + "_" + copy + ".h5")).string());
      // The second copy checkpoints at every sample: provenance keys leave the run alone.
      args.push_back(copy == std::string("a") ? "checkpoint_seconds=60"
                                              : "checkpoint_seconds=1e-9");
      runs.push_back(args);
    }
  for (int s : run_all(runs)) ASSERT_EQ(s, 0);
  for (const Case& c : cases) {
    const std::string a = (dir / (c.name + "_a.h5")).string();
    const std::string b = (dir / (c.name + "_b.h5")).string();
    ASSERT_GT(summary(a, "mu").n_blocks, 0) << c.name;
    EXPECT_EQ(H5Reader(a).attr_string("/", "git_version"),
              H5Reader(b).attr_string("/", "git_version"));
    const std::vector<std::string> diff = differences(a, b);
    std::string list;
    for (const std::string& d : diff) list += " " + d;
    EXPECT_TRUE(diff.empty()) << c.name << ":" << list;
  }
  fs::remove_all(dir);
}

// Strain 10: at strain 3 seed 2's phi lies 5-6 error bars from seeds 1 and 3 (0.7655 +- 0.0019
// against 0.7775 +- 0.0009 and 0.7762 +- 0.0017), because phi's block average is far from
// converged there (tau_int 30-60 samples for 22-30 blocks; summary/phi/converged = 0): the
// error bar is too small, not the seeds incompatible. At strain 10 the pairs agree within
// ~2 error bars (phi's errors are extrapolated from the blocking curve, error_method 1:
// 0.0015, 0.0026, 0.0047 for seeds 1-3, only seed 1's flagged converged; mu's is converged).
TEST(Determinism, DifferentSeedsGiveCompatibleSummaries) {
  const fs::path dir = work_dir();
  const std::vector<int> seeds = {1, 2, 3};
  std::vector<std::vector<std::string>> runs;
  for (int seed : seeds)
    runs.push_back({"I_over_J=0", "inertial_number=0.1", "n_grains=100", "band_margin=2",
                    "strain=10", "sample_strain=0.01", "seed=" + std::to_string(seed),
                    "output=" + (dir / ("seed" + std::to_string(seed) + ".h5")).string()});
  for (int s : run_all(runs)) ASSERT_EQ(s, 0);
  auto file = [&](int seed) { return (dir / ("seed" + std::to_string(seed) + ".h5")).string(); };
  for (const char* name : {"mu", "phi"})
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const Estimate a = summary(file(seeds[i]), name);
      // Error bars from enough blocks to mean something, and not zero.
      EXPECT_GE(a.n_blocks, 10) << name << " seed " << seeds[i];
      EXPECT_GT(a.stderr_, 0.0) << name << " seed " << seeds[i];
      for (std::size_t j = i + 1; j < seeds.size(); ++j) {
        const Estimate b = summary(file(seeds[j]), name);
        EXPECT_NE(bits(a.mean), bits(b.mean)) << name << ": seeds " << seeds[i] << " and "
                                              << seeds[j] << " gave the same run";
        EXPECT_LT(std::abs(a.mean - b.mean), 4.0 * std::hypot(a.stderr_, b.stderr_))
            << name << ": seed " << seeds[i] << " " << a.mean << " +- " << a.stderr_
            << ", seed " << seeds[j] << " " << b.mean << " +- " << b.stderr_;
      }
    }
  fs::remove_all(dir);
}
