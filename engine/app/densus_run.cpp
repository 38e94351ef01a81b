// densus_run: runs one point. Usage: densus_run [--campaign=FILE] key=value ...
// (densus_run --help lists keys). --campaign records FILE's path and text in the result.
// SIGINT/SIGTERM: the run checkpoints at its next sample and exits with status 130; running
// the same command again resumes it. A point is run by one process at a time: the run holds
// an exclusive lock on <output>.lock, and a second process of the same point waits for it
// (e.g. a runner restarted while the children of a killed one still write their checkpoints).
// While it runs, <output>.progress holds its phase and strain for the campaign runner
// (run.hpp, progress_path).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "engine/run.hpp"

namespace {
volatile std::sig_atomic_t stop_requested = 0;  // set by the signal handler only
void on_signal(int) { stop_requested = 1; }

/// <output>.progress (run.hpp, progress_path): "<phase> <done> <total>", replaced whole at most
/// once a second, so that a reader never sees half a line; removed when the run ends.
class ProgressFile {
 public:
  explicit ProgressFile(std::string path) : path_(std::move(path)) {}
  ~ProgressFile() { std::filesystem::remove(path_, ignored_); }
  void write(const char* phase, double done, double total) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const std::string tmp = path_ + ".tmp";
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%s %.6g %.6g\n", phase, done, total);
      if (std::fclose(f) == 0) std::filesystem::rename(tmp, path_, ignored_);
    }  // best effort, like the log: progress is never worth failing a run for
  }

 private:
  std::string path_;
  std::chrono::steady_clock::time_point last_{};
  std::error_code ignored_;
};
}  // namespace

int main(int argc, char** argv) {
  using namespace densus;
  RunParams p;
  std::string campaign_text;
  try {
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--help" || arg == "-h") {
        std::printf(
            "usage: densus_run [--campaign=FILE] key=value ...\nunits: rho = P = d = 1\n\n");
        for (const ParamInfo& info : param_table())
          std::printf("  %-20s [%s] %s (default %s)\n", info.key.c_str(), info.unit.c_str(),
                      info.doc.c_str(), get_param(RunParams{}, info.key).c_str());
        return 0;
      }
      if (arg.rfind("--campaign=", 0) == 0) {
        const std::string file = arg.substr(11);
        std::ifstream in(file);
        if (!in) throw std::invalid_argument("cannot read campaign file '" + file + "'");
        std::ostringstream text;
        text << in.rdbuf();
        campaign_text = "# campaign file: " + file + "\n" + text.str();
        continue;
      }
      const auto eq = arg.find('=');
      if (eq == std::string::npos)
        throw std::invalid_argument("expected key=value, got '" + arg + "'");
      set_param(p, arg.substr(0, eq), arg.substr(eq + 1));
    }
    validate(p);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const std::filesystem::path dir = std::filesystem::path(p.output).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    const std::string lock_path = p.output + ".lock";
    const int lock = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0 || flock(lock, LOCK_EX | LOCK_NB) != 0) {
      if (lock >= 0 && errno == EWOULDBLOCK) {
        std::fprintf(stderr, "densus_run: %s is held by another process of this point; waiting\n",
                     lock_path.c_str());
        if (flock(lock, LOCK_EX) != 0 && !stop_requested)
          throw std::runtime_error("lock " + lock_path + ": " + std::strerror(errno));
        if (stop_requested) return 130;
      } else {
        throw std::runtime_error("cannot lock " + lock_path + ": " + std::strerror(errno));
      }
    }
    // Holding the lock, this is the only process of the point: a .tmp left by a killed write
    // of its result, checkpoint or final state is garbage (the files are renamed when whole).
    for (const std::string& f : {p.output, checkpoint_path(p), state_path(p)})
      std::filesystem::remove(f + ".tmp");
    RunHooks hooks;
    ProgressFile progress_file(progress_path(p));
    hooks.dilation_progress = [&](double done, double total) {
      progress_file.write("dilation", done, total);
    };
    // On a terminal one line rewritten in place; in a log a line per tenth of the run.
    const bool terminal = isatty(STDERR_FILENO);
    hooks.progress = [&, terminal, next = 0.1](double done, double total) mutable {
      progress_file.write("shear", done, total);
      if (terminal) {
        std::fprintf(stderr, "\rstrain %.3f / %.3f", done, total);
      } else if (done >= next * total) {
        std::fprintf(stderr, "strain %.3f / %.3f\n", done, total);
        while (next * total <= done) next += 0.1;
      }
    };
    hooks.should_stop = [] { return stop_requested != 0; };
    const RunReport r = run_point(p, campaign_text, hooks);
    if (terminal) std::fprintf(stderr, "\n");
    if (r.status == "interrupted") {
      if (std::filesystem::exists(checkpoint_path(p)))
        std::fprintf(stderr, "densus_run: interrupted; checkpoint %s\n",
                     checkpoint_path(p).c_str());
      else
        std::fprintf(stderr, "densus_run: interrupted during the preparation; nothing kept\n");
      return 130;
    }
    std::printf("wrote %s (%s, from %s): %lld steps, %.1f s, %.2f ns per particle-step\n",
                p.output.c_str(), r.status.c_str(), r.started_from.c_str(),
                static_cast<long long>(r.steps), r.wall_seconds,
                1e9 / r.particle_steps_per_second);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\ndensus_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
