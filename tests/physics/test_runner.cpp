// The campaign runner end to end, on tiny campaigns through the real densus_run: a campaign
// runs; a second invocation skips every point; changing one point's parameter reruns only it;
// a bad file starts nothing; a failed point does not stop the others; Ctrl-C stops cleanly and
// the point resumes from its checkpoint. And a phi search driven by results on disk.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "campaigns/runner/chain.hpp"
#include "campaigns/runner/manifest.hpp"
#include "engine/io/h5.hpp"

namespace fs = std::filesystem;
using namespace densus;
using namespace densus::campaign;

namespace {

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

struct Result {
  int status;
  std::string output;
};

/// Runs densus_campaign with `args` (stdout and stderr together).
Result run_campaign(const std::string& args) {
  const std::string cmd = (bin_dir() / "densus_campaign").string() + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

int count(const std::string& text, const std::string& word) {
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

int results_in(const fs::path& dir) {
  int n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      n += name.size() == 19 && name.ends_with(".h5");  // <16 hex>.h5, not .state.h5
    }
  return n;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::temp_directory_path() /
           ("densus-runner-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    fs::create_directories(root);
  }
  void TearDown() override { fs::remove_all(root); }
  std::string args(const std::string& file) {
    return (root / file).string() + " --tier tiny --jobs 2 --results " +
           (root / "results").string();
  }
  fs::path root;
};

const std::string tiny_head =
    "[defaults]\nn_grains = 50\nband_margin = 2\nstrain = 0.05\nsample_strain = 0.01\n"
    "[tiers.tiny]\n";
const std::string three_points = tiny_head +
                                 "[[points]]\nI_over_J = 0\ninertial_number = 0.1\n"
                                 "[[points]]\nI_over_J = 10\ninertial_number = 0.1\n"
                                 "[[points]]\nI_over_J = 0\ninertial_number = 0.2\n";
}  // namespace

TEST_F(Runner, SkipsWhatIsDoneAndRerunsOnlyWhatChanged) {
  write(root / "c.toml", three_points);
  const Result first = run_campaign(args("c.toml"));
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_EQ(count(first.output, "\nstart ") + (first.output.rfind("start ", 0) == 0), 3);
  const fs::path dir = root / "results" / "c" / "tiny";
  EXPECT_EQ(results_in(dir), 3);
  EXPECT_EQ(count(read(dir / "manifest.tsv"), "\tdone\t"), 3);

  const Result second = run_campaign(args("c.toml"));
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_EQ(count(second.output, "start "), 0) << second.output;
  EXPECT_EQ(count(second.output, "skipped "), 3);
  EXPECT_EQ(count(read(dir / "manifest.tsv"), "\tskipped\t"), 3);

  std::string changed = three_points;
  changed.replace(changed.rfind("0.2"), 3, "0.25");
  write(root / "c.toml", changed);
  const Result third = run_campaign(args("c.toml"));
  ASSERT_EQ(third.status, 0) << third.output;
  EXPECT_EQ(count(third.output, "start "), 1) << third.output;
  EXPECT_EQ(count(third.output, "skipped "), 2);
  const std::size_t start = third.output.find("start ");
  ASSERT_NE(start, std::string::npos);
  EXPECT_NE(
      third.output.substr(start, third.output.find('\n', start) - start).find("[[points]] #3"),
      std::string::npos);
  EXPECT_EQ(results_in(dir), 4);  // the old result stays: nothing is overwritten
}

TEST_F(Runner, ABadFileStartsNothing) {
  write(root / "good.toml", three_points);
  write(root / "bad.toml", tiny_head +
                               "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n"
                               "mu_q = 0.3\n");
  const Result r = run_campaign(args("good.toml") + " " + (root / "bad.toml").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.toml:10: 'mu_q': unknown key (did you mean 'mu_p'?)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("nothing was started"), std::string::npos);
  EXPECT_FALSE(fs::exists(root / "results"));
  const Result missing = run_campaign(args("nowhere.toml"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("nowhere.toml: no such campaign file"), std::string::npos);
}

TEST_F(Runner, ASecondRunnerOnTheSameResultsRefuses) {
  write(root / "c.toml", three_points);
  const fs::path dir = root / "results" / "c" / "tiny";
  fs::create_directories(dir);
  const int fd = open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running densus_campaign holds it
  const Result r = run_campaign(args("c.toml"));
  close(fd);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("another densus_campaign is running on"), std::string::npos) << r.output;
  EXPECT_EQ(results_in(dir), 0);
}

TEST_F(Runner, AFailedPointDoesNotStopTheOthers) {
  write(root / "f.toml", tiny_head +
                             "[[points]]\nI_over_J = 0\ninertial_number = 0.1\n"
                             "start_from = \"/nonexistent/x.state.h5\"\n"
                             "[[points]]\nI_over_J = 0\ninertial_number = 0.2\n");
  const Result r = run_campaign(args("f.toml") + " --jobs 1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("failed "), std::string::npos);
  const std::string manifest = read(root / "results" / "f" / "tiny" / "manifest.tsv");
  EXPECT_EQ(count(manifest, "\tfailed\t"), 1) << manifest;
  EXPECT_EQ(count(manifest, "\tdone\t"), 1) << manifest;
}

// A point costs ~ strain/I particle-steps, each 2.5 x dearer wet than dry (point.hpp): by
// default the cheapest ready run in core-seconds starts first, with --order file the files'
// order. The wet point #4 has the fewest particle-steps but comes after the dry #3.
TEST_F(Runner, TheCheapestRunStartsFirstUnlessTheFileOrderIsAsked) {
  const std::string points = tiny_head +
                             "[[points]]\nI_over_J = 0\ninertial_number = 0.1\n"
                             "[[points]]\nI_over_J = 0\ninertial_number = 0.4\n"
                             "[[points]]\nI_over_J = 0\ninertial_number = 0.2\n"
                             "[[points]]\nI_over_J = 10\ninertial_number = 0.4\n"
                             "dilation_strain = 0\n";
  auto started = [](const std::string& output) {  // the points' numbers, in start order
    std::string order;
    const std::regex start("start [0-9a-f]{16} .*\\[\\[points\\]\\] #([0-9])");
    for (std::sregex_iterator m(output.begin(), output.end(), start), end; m != end; ++m)
      order += (*m)[1].str();
    return order;
  };
  write(root / "cheap.toml", points);
  const Result cheapest = run_campaign(args("cheap.toml") + " --jobs 1");
  ASSERT_EQ(cheapest.status, 0) << cheapest.output;
  EXPECT_EQ(started(cheapest.output), "2341") << cheapest.output;
  write(root / "file.toml", points);
  const Result in_file = run_campaign(args("file.toml") + " --jobs 1 --order file");
  ASSERT_EQ(in_file.status, 0) << in_file.output;
  EXPECT_EQ(started(in_file.output), "1234") << in_file.output;
  const Result bad = run_campaign(args("file.toml") + " --order fastest");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--order must be cheapest or file, not 'fastest'"),
            std::string::npos)
      << bad.output;
}

// continuation = "higher_I": the points of a grid run in order of decreasing I, each from the
// final state of the one before; a rerun skips them all; a failed point fails those after it.
TEST_F(Runner, AContinuationRunsDownInIFromEachFinalState) {
  write(root / "s.toml", tiny_head +
                             "[[grids]]\nI_over_J = [0]\ninertial_number = [0.1, 0.3, 0.2]\n"
                             "continuation = \"higher_I\"\n");
  const Result first = run_campaign(args("s.toml"));
  ASSERT_EQ(first.status, 0) << first.output;
  const std::size_t at3 = first.output.find("inertial_number=0.3) (no result"),
                    at2 = first.output.find("inertial_number=0.2) (no result"),
                    at1 = first.output.find("inertial_number=0.1) (no result");
  ASSERT_TRUE(at3 != std::string::npos && at2 != std::string::npos && at1 != std::string::npos)
      << first.output;
  EXPECT_TRUE(at3 < at2 && at2 < at1) << first.output;
  const fs::path dir = root / "results" / "s" / "tiny";
  std::map<double, std::string> path_of;  // I -> result
  std::istringstream manifest(read(dir / "manifest.tsv"));
  std::string line;
  std::getline(manifest, line);
  while (std::getline(manifest, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string c; std::getline(row, c, '\t');) cells.push_back(c);
    ASSERT_GE(cells.size(), 12u) << line;
    path_of[std::stod(cells[4])] = cells[11];
  }
  ASSERT_EQ(path_of.size(), 3u);
  auto started_from = [](const std::string& result) {
    return H5Reader(result).attr_string("/", "started_from");
  };
  auto state_of = [](const std::string& result) {
    return result.substr(0, result.size() - 3) + ".state.h5";
  };
  EXPECT_EQ(started_from(path_of[0.3]), "fresh");
  EXPECT_EQ(started_from(path_of[0.2]), state_of(path_of[0.3]));
  EXPECT_EQ(started_from(path_of[0.1]), state_of(path_of[0.2]));

  const Result second = run_campaign(args("s.toml"));
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_EQ(count(second.output, "start "), 0) << second.output;

  write(root / "f.toml", tiny_head + "[[grids]]\nI_over_J = [0]\ninertial_number = [0.1, 0.2]\n"
                                     "continuation = \"higher_I\"\n"
                                     "start_from = \"/nonexistent.state.h5\"\n");
  const Result failed = run_campaign(args("f.toml"));
  EXPECT_EQ(failed.status, 1) << failed.output;
  const std::string m = read(root / "results" / "f" / "tiny" / "manifest.tsv");
  EXPECT_EQ(count(m, "\tfailed\t"), 2) << m;
  EXPECT_NE(m.find("not started: the point it continues from"), std::string::npos) << m;
}

// Progress in a log (stdout not a terminal): the status lines show each running point's
// phase and strain, read from its progress file (engine/run.hpp), which is gone at the end.
TEST_F(Runner, ALogShowsEachRunningPointsDilationAndStrain) {
  write(root / "p.toml",
        "[defaults]\nn_grains = 50\nband_margin = 2\ndilation_strain = 0.5\nstrain = 1\n"
        "[tiers.tiny]\n[[points]]\nI_over_J = 10\ninertial_number = 0.003\n");
  const Result r = run_campaign(args("p.toml") + " --status-every 0.5");
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  std::string line;
  double dilated = 0.0, sheared = 0.0;
  const std::regex dilating("dilating ([0-9.]+) / 0\\.50"), strain("strain ([0-9.]+) / 1\\.00");
  for (std::istringstream in(r.output); std::getline(in, line);) {
    if (std::regex_search(line, m, dilating)) dilated = std::max(dilated, std::stod(m[1]));
    if (std::regex_search(line, m, strain)) sheared = std::max(sheared, std::stod(m[1]));
  }
  EXPECT_GT(dilated, 0.0) << r.output;
  EXPECT_GT(sheared, 0.0) << r.output;
  for (const auto& e : fs::directory_iterator(root / "results" / "p" / "tiny"))
    EXPECT_NE(e.path().extension(), ".progress") << e.path();
}

TEST_F(Runner, InterruptStopsCleanlyAndTheRunResumesFromItsCheckpoint) {
  write(root / "long.toml",
        "[defaults]\nn_grains = 50\nband_margin = 2\nstrain = 1\n[tiers.tiny]\n"
        "[[points]]\nI_over_J = 0\ninertial_number = 0.003\n");
  const fs::path dir = root / "results" / "long" / "tiny";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string exe = (bin_dir() / "densus_campaign").string();
    const std::string file = (root / "long.toml").string(), res = (root / "results").string();
    freopen((root / "out.txt").c_str(), "w", stdout);
    execl(exe.c_str(), exe.c_str(), file.c_str(), "--tier", "tiny", "--results", res.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run reports shear progress, then interrupt the runner.
  bool shearing = false;
  for (int i = 0; i < 300 && !shearing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (fs::exists(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".log" && read(e.path()).find("strain ") != std::string::npos)
          shearing = true;
  }
  ASSERT_TRUE(shearing);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(results_in(dir), 0);
  EXPECT_EQ(count(read(dir / "manifest.tsv"), "\tinterrupted\t"), 1);
  const std::string out = read(root / "out.txt");  // an interrupted run is not a failed one
  EXPECT_NE(out.find("0 failed"), std::string::npos) << out;
  EXPECT_EQ(out.find("1 failed"), std::string::npos) << out;
  int checkpoints = 0;
  for (const auto& e : fs::directory_iterator(dir))
    checkpoints += e.path().string().ends_with(".ckpt.h5");
  EXPECT_EQ(checkpoints, 1);

  const Result resumed = run_campaign(args("long.toml"));
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(results_in(dir), 1);
  bool from_checkpoint = false;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".log")
      from_checkpoint = read(e.path()).find("from checkpoint") != std::string::npos;
  EXPECT_TRUE(from_checkpoint);
}

namespace {
/// A complete result as densus_run writes it, with a model phi(I) in /summary/phi.
void fake_result(const RunParams& p, double phi) {
  H5Writer h5(p.output);
  h5.attr("/", "complete", std::int64_t{1});
  h5.attr("/", "git_version", std::string("test"));
  for (const ParamInfo& info : param_table())
    h5.attr("/parameters", info.key, get_param(p, info.key));
  h5.attr("summary/phi", "mean", phi);
  h5.commit();
}
double model_phi(double I) { return 0.80 - 0.35 * std::sqrt(I / 10.0 + 0.7 * I * I); }
}  // namespace

TEST_F(Runner, PhiSearchRecordsItsIteratesAndResumesFromResults) {
  Point pt;
  pt.label = "[[points]] #1";
  pt.control = Control::phi_target;
  pt.phi_target = 0.78;
  pt.phi_tolerance = 0.001;
  pt.params.I_over_J = 10;
  pt.params.inertial_number = 0.3;
  pt.explicit_keys = {"n_grains"};
  const std::string dir = (root / "phi").string();
  fs::create_directories(dir);
  Chain chain(pt, "phi", dir);
  while (campaign::Run* r = chain.next()) {  // (Run alone names testing::Test::Run here)
    fake_result(r->params, model_phi(r->params.inertial_number));
    chain.finished(*r, 0);
  }
  ASSERT_FALSE(chain.failed()) << chain.outcome();
  EXPECT_GE(chain.runs().size(), 2u);
  EXPECT_NEAR(*chain.runs().back().phi, 0.78, 0.001);
  write_manifest(dir, {chain});
  EXPECT_EQ(count(read(fs::path(dir) / "manifest.tsv"), "\tdone\t"),
            static_cast<int>(chain.runs().size()));

  Chain again(pt, "phi", dir);  // a new invocation: every iterate is found on disk
  EXPECT_EQ(again.next(), nullptr);
  EXPECT_TRUE(again.over());
  EXPECT_FALSE(again.failed());
  EXPECT_EQ(again.runs().size(), chain.runs().size());
  for (const campaign::Run& r : again.runs()) EXPECT_EQ(r.status, "skipped");
}
