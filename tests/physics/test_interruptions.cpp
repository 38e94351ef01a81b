// Interruptions (issue 9): a tiny campaign run by densus_campaign while the test kills, with
// SIGKILL at random moments (fixed seed), either the runner or one of its densus_run points,
// 30 times. After every kill: every result the manifest calls finished opens and is complete,
// and every HDF5 file left in the results directory (results, final states, checkpoints)
// reads back whole. Then an uninterrupted rerun completes the campaign, and the summaries and
// time series of its dry points are bit-identical to those of a campaign that was never
// interrupted (wet points are not, yet: see the comparison below).
//
// test_runner.cpp covers Ctrl-C (SIGTERM, a clean checkpoint) and test_restart.cpp one
// interrupted run in-process; this test is about the abrupt end, at any moment, of either
// process. The test process is a child subreaper, so the densus_run of a killed runner (which
// receive SIGTERM as their parent-death signal, checkpoint and exit) become its children: it
// waits for them before looking at the files and before starting the next runner.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "engine/io/checkpoint.hpp"
#include "engine/io/h5.hpp"

namespace fs = std::filesystem;
using namespace densus;

namespace {

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three points, two dry and one wet (I/J = 10: drag, Archimedes and the fluid profile), each
// about a second of one core; a checkpoint at (almost) every sample. The aspects keep each
// gap within one profile bin count, round(H/d) = 10, through the whole run (checked below):
// a run resumed where the gap rounds otherwise crashes (test_restart.cpp,
// DISABLED_ResumesBitIdenticallyAfterTheGapChangedItsBinCount).
const std::string campaign =
    "[defaults]\nn_grains = 60\nband_margin = 2\nstrain = 1.5\nsample_strain = 0.01\n"
    "checkpoint_seconds = 0.02\n[tiers.tiny]\n"
    "[[points]]\nI_over_J = 0\ninertial_number = 0.1\nseed = 3\naspect = 1.2\n"
    "[[points]]\nI_over_J = 0\ninertial_number = 0.15\nseed = 4\naspect = 1.1\n"
    "[[points]]\nI_over_J = 10\ninertial_number = 0.1\nseed = 5\naspect = 1.2\n";

/// Starts densus_campaign on `file` (2 jobs), its output appended to `log`.
pid_t start_runner(const fs::path& file, const fs::path& results, const fs::path& log) {
  const std::string exe = (bin_dir() / "densus_campaign").string();
  std::fflush(nullptr);  // or the child's freopen writes our buffered output again
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "a", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    execl(exe.c_str(), exe.c_str(), file.c_str(), "--tier", "tiny", "--jobs", "2", "--results",
          results.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// The densus_run processes whose parent is `parent`.
std::vector<pid_t> points_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read(e.path() / "stat");  // "pid (comm) state ppid ..."
    const auto close = stat.rfind(')');
    if (close == std::string::npos || stat.find("(densus_run)") == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent &&
        state != 'Z')
      out.push_back(std::stoi(name));
  }
  return out;
}

/// Waits for every child of this process: the runner and, as subreaper, its orphaned points.
void reap_everything() {
  while (true) {
    const pid_t pid = waitpid(-1, nullptr, 0);
    if (pid < 0 && errno == ECHILD) return;
  }
}

struct Row {
  std::string id, status, path;
};

std::vector<Row> manifest(const fs::path& dir) {
  std::vector<Row> rows;
  std::istringstream in(read(dir / "manifest.tsv"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, '\t');) cells.push_back(c);
    if (cells.size() >= 12) rows.push_back({cells[0], cells[8], cells[11]});
  }
  return rows;
}

/// After a kill: what the manifest calls finished is complete, and no HDF5 file is corrupt.
void expect_nothing_corrupt(const fs::path& dir, const std::string& when) {
  if (!fs::exists(dir)) return;
  for (const Row& r : manifest(dir)) {
    if (r.status != "done" && r.status != "skipped") continue;
    try {
      H5Reader h5(r.path);
      EXPECT_EQ(h5.attr_int64("/", "complete"), 1) << r.path << " " << when;
      EXPECT_TRUE(h5.exists("summary/mu")) << r.path << " " << when;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "finished result unreadable " << when << ": " << e.what();
    }
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!name.ends_with(".h5")) continue;  // .h5.tmp: a write the kill cut short, never used
    try {
      if (name.ends_with(".ckpt.h5") || name.ends_with(".state.h5")) {
        const Checkpoint c = read_checkpoint(e.path().string());
        EXPECT_FALSE(c.scene.particles.x.empty()) << name << " " << when;
      } else {
        H5Reader h5(e.path().string());
        EXPECT_EQ(h5.attr_int64("/", "complete"), 1) << name << " " << when;
        for (const std::string& s : h5.children("summary"))
          h5.attr_double("summary/" + s, "mean");
      }
    } catch (const std::exception& ex) {
      ADD_FAILURE() << "corrupt " << name << " " << when << ": " << ex.what();
    }
  }
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// Bit for bit (a NaN equals itself; == would say it differs).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (bits(a[i]) != bits(b[i])) return false;
  return true;
}

/// Every summary value and time series of two results, bit for bit; returns the differences.
std::vector<std::string> differences(const std::string& a, const std::string& b) {
  std::vector<std::string> out;
  H5Reader ra(a), rb(b);
  if (ra.children("summary") != rb.children("summary")) return {"summary names"};
  for (const std::string& s : ra.children("summary"))
    for (const char* attr : {"mean", "stderr", "n_blocks"})
      if (bits(ra.attr_double("summary/" + s, attr)) != bits(rb.attr_double("summary/" + s, attr)))
        out.push_back("summary/" + s + "/" + attr);
  for (const std::string& t : ra.children("timeseries"))
    if (!same_bits(ra.dataset_doubles("timeseries/" + t), rb.dataset_doubles("timeseries/" + t)))
      out.push_back("timeseries/" + t);
  return out;
}

/// The result files of a directory, by id.
std::map<std::string, std::string> results_in(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const Row& r : manifest(dir)) out[r.id] = r.path;
  return out;
}

}  // namespace

TEST(Interruptions, KilledAtRandomTheCampaignResumesToTheUninterruptedResults) {
  const fs::path root =
      fs::temp_directory_path() / ("densus-interruptions-" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path file = root / "c.toml", log = root / "runner.log";
  std::ofstream(file) << campaign;
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);

  // The reference: never interrupted.
  const fs::path ref_dir = root / "reference" / "c" / "tiny";
  {
    const pid_t pid = start_runner(file, root / "reference", log);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(log);
  }
  const auto reference = results_in(ref_dir);
  ASSERT_EQ(reference.size(), 3u);
  for (const auto& [id, path] : reference) {  // the precondition of the campaign above
    H5Reader h5(path);
    const double bins = static_cast<double>(h5.dataset_doubles("profiles/phi").size());
    for (double gap : h5.dataset_doubles("timeseries/gap"))
      ASSERT_LT(std::abs(gap - bins), 0.48)
          << id << ": the gap leaves " << bins << " profile bins, where a resumed run would "
          << "crash on the band observer's bin count; pick another aspect for this point";
  }

  const fs::path results = root / "killed", dir = results / "c" / "tiny";
  std::mt19937_64 rng(9);
  auto seconds = [&rng](double lo, double hi) {
    return std::chrono::duration<double>(lo + (hi - lo) * (rng() % 1000) / 1000.0);
  };
  int runner_kills = 0, point_kills = 0, completions = 0, resumed_dry = 0, resumed_wet = 0;
  // Compares a completed campaign with the reference: every point bit for bit, dry and wet
  // (the checkpoint carries the fluid's state).
  auto compare = [&](const std::string& when) {
    const auto got = results_in(dir);
    ASSERT_EQ(got.size(), reference.size()) << when;
    for (const auto& [id, ref] : reference) {
      ASSERT_TRUE(got.count(id)) << id << " " << when;
      H5Reader h5(got.at(id));
      const std::string from = h5.attr_string("/", "started_from");
      const bool wet = std::stod(h5.attr_string("parameters", "I_over_J")) > 0.0;
      if (from == "checkpoint") ++(wet ? resumed_wet : resumed_dry);
      const auto diff = differences(ref, got.at(id));
      EXPECT_TRUE(diff.empty()) << id << " (" << from << ") " << when << ": " << diff.size()
                                << " differ, first " << (diff.empty() ? "" : diff[0]);
    }
  };

  for (int round = 0; runner_kills + point_kills < 30 && round < 200; ++round) {
    const std::string when = "after round " + std::to_string(round);
    const pid_t runner = start_runner(file, results, log);
    std::this_thread::sleep_for(seconds(0.05, 0.7));
    const std::vector<pid_t> points = points_of(runner);
    if (!points.empty() && rng() % 2) {
      kill(points[rng() % points.size()], SIGKILL);
      ++point_kills;
      std::this_thread::sleep_for(seconds(0.0, 0.4));
    }
    int status = 0;
    if (waitpid(runner, &status, WNOHANG) == 0) {
      kill(runner, SIGKILL);
      ++runner_kills;
      waitpid(runner, &status, 0);
    }
    reap_everything();
    expect_nothing_corrupt(dir, when);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {  // it finished between two kills
      ++completions;
      compare(when);
      fs::remove_all(results);  // and again, until 30 kills
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(runner_kills + point_kills, 30);
  EXPECT_GE(runner_kills, 5);
  EXPECT_GE(point_kills, 5);

  // Resume without interruption: the campaign completes, with the reference's results.
  const pid_t pid = start_runner(file, results, log);
  int status = 0;
  waitpid(pid, &status, 0);
  reap_everything();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(log);
  for (const Row& r : manifest(dir))
    EXPECT_TRUE(r.status == "done" || r.status == "skipped") << r.id << " " << r.status;
  expect_nothing_corrupt(dir, "at the end");
  compare("at the end");
  // The resume path was exercised: some dry result came from a checkpoint.
  EXPECT_GT(resumed_dry, 0);
  std::printf("%d runner kills, %d point kills, %d completions between kills; results resumed "
              "from a checkpoint: %d dry, %d wet\n",
              runner_kills, point_kills, completions, resumed_dry, resumed_wet);
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}
