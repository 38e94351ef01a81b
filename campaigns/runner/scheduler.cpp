#include "campaigns/runner/scheduler.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <thread>

#include "engine/run.hpp"

namespace densus::campaign {

namespace {
using Clock = std::chrono::steady_clock;

volatile sig_atomic_t signals_seen = 0;  // written by the handler only
void on_signal(int) { signals_seen = signals_seen + 1; }

void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct Child {
  pid_t pid;
  Chain* chain;
  Run* run;
  Clock::time_point start;
  std::string phase;  ///< from the run's progress file: "dilation", "shear", or "" (before)
  double done = 0.0, total = 0.0;
  Clock::time_point phase_seen;  ///< when this phase was first read, at strain phase_done0
  double phase_done0 = 0.0;
  double sheared0 = -1.0;  ///< strain sheared when first read (> 0 for a resumed run); < 0: not yet
  /// The strain the run's estimated cost spans: its dilation and its shear (point.hpp,
  /// sheared_strain), at the share of it a run with error targets is expected to take.
  double expected_strain = 0.0;
  /// The strain sheared so far, dilation included, from the last progress read.
  double sheared() const {
    const double dilation = sheared_strain(run->params) - run->params.strain;
    return phase == "dilation" ? done : phase == "shear" ? dilation + done : 0.0;
  }
  /// Done, in units of the run's estimated cost: past 1 when the run goes on beyond the strain
  /// its estimate expected (its cost then grows with it, so that the ETA keeps counting it).
  double share() const { return sheared() / expected_strain; }
  /// The share of the estimate a resumed run had done before this invocation.
  double prior_share() const {
    return sheared0 > 0.0 ? std::min(1.0, sheared0 / expected_strain) : 0.0;
  }

  /// Seconds to the end of the phase at the rate since it was first seen; < 0 while unknown.
  double phase_eta() const {
    const double rate = (done - phase_done0) /
                        std::chrono::duration<double>(Clock::now() - phase_seen).count();
    return rate > 0.0 ? (total - done) / rate : -1.0;
  }
};

std::string now_text() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

/// Starts densus_run for `run`; its output goes to the run's log.
Child spawn(const std::string& engine, Chain& chain, Run& run) {
  std::filesystem::create_directories(std::filesystem::path(run.log).parent_path());
  const int fd = open(run.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open log " + run.log + ": " + std::strerror(errno));
  const std::vector<std::string> args = engine_arguments(engine, run.params, run.campaign);
  std::string header = "=== " + now_text() + " densus_campaign: " + chain.point().label + "\n";
  for (const std::string& a : args) header += a + " ";
  header += "\n";
  if (write(fd, header.data(), header.size()) < 0) {
  }  // the log is best effort
  std::filesystem::remove(progress_path(run.params));  // a killed run's, not this one's

  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(130);
    const int null = open("/dev/null", O_RDONLY);
    dup2(null, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    if (!getenv("OMP_NUM_THREADS")) setenv("OMP_NUM_THREADS", "1", 1);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fd);
  run.status = "running";
  Child child{pid, &chain, &run, Clock::now(), "", 0.0, 0.0, Clock::now(), 0.0};
  child.expected_strain = chain.costs().cap_share(run.params) * sheared_strain(run.params);
  return child;
}

/// Reads the child's progress file (engine/run.hpp, progress_path): phase, done, total.
void read_progress(Child& c) {
  std::FILE* f = std::fopen(progress_path(c.run->params).c_str(), "r");
  if (!f) return;  // not written yet
  char phase[16];
  double done, total;
  if (std::fscanf(f, "%15s %lf %lf", phase, &done, &total) == 3) {
    if (c.phase != phase) {  // a new phase, or the first reading of a resumed run's
      c.phase = phase;
      c.phase_seen = Clock::now();
      c.phase_done0 = done;
    }
    c.done = done;
    c.total = total;
    if (c.sheared0 < 0.0 && (c.phase == "dilation" || c.phase == "shear"))
      c.sheared0 = c.sheared();  // what a resumed run had done before this invocation
  }
  std::fclose(f);
}

int exit_status(int wstatus) {
  if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
  if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
  return 1;
}

/// Runs done and skipped, and chains failed, so far.
CampaignStatus count(const std::vector<Chain>& chains) {
  CampaignStatus s;
  for (const Chain& c : chains) {
    s.failed += c.failed();
    for (const Run& r : c.runs()) {
      s.finished += r.status == "done";
      s.skipped += r.status == "skipped";
    }
  }
  return s;
}

std::string event_line(const Run& r, const Chain& c, double seconds) {
  std::string line = r.status + " " + r.id + " " + c.campaign() + " " + c.point().label;
  if (r.iteration > 0) line += " iteration " + std::to_string(r.iteration);
  if (seconds > 0.0) line += " (" + Progress::duration(seconds) + ")";
  if (r.phi) line += " phi = " + std::to_string(*r.phi);
  if (!r.note.empty() && r.status != "done") line += ": " + r.note;
  return line;
}
}  // namespace

std::vector<std::string> engine_arguments(const std::string& engine, const RunParams& p,
                                          const std::string& campaign) {
  std::vector<std::string> args = {engine};
  if (!campaign.empty())
    args.push_back("--campaign=" + std::filesystem::absolute(campaign).string());
  for (const ParamInfo& info : param_table())
    args.push_back(info.key + "=" + get_param(p, info.key));
  return args;
}

bool run_chains(std::vector<Chain>& chains, const SchedulerOptions& options, Progress& progress,
                const std::function<void()>& changed) {
  install_handlers();
  std::vector<Run*> ready;  // runs waiting for a free job, in the order they became ready
  std::vector<Chain*> owner;
  double cost_known = 0.0, cost_done = 0.0;
  double cost_done_here = 0.0;  // of cost_done, without what resumed runs had done before
  auto collect = [&](Chain& c) {  // asks a chain for its next run, reports what it skipped
    const std::size_t before = c.runs().size();
    Run* r = c.next();
    for (std::size_t i = before; i < c.runs().size(); ++i)
      if (c.runs()[i].status == "skipped") progress.event(event_line(c.runs()[i], c, 0.0));
    if (c.over() && c.point().control == Control::phi_target)
      progress.event("search " + c.campaign() + " " + c.point().label + ": " + c.outcome());
    if (r) ready.push_back(r), owner.push_back(&c), cost_known += r->cost;
  };
  // A chain, then while it is over the continuation waiting on it, and so on down.
  auto collect_from = [&](Chain& c) {
    collect(c);
    for (Chain* x = &c; x->over() && x->successor() && !x->successor()->over();) {
      x = x->successor();
      collect(*x);
    }
  };
  for (Chain& c : chains) collect_from(c);
  changed();

  std::vector<Child> running;
  int signalled = 0;
  Clock::time_point kill_at;
  while (!ready.empty() || !running.empty()) {
    if (signals_seen == 0)
      while (!ready.empty() && static_cast<int>(running.size()) < options.jobs) {
        std::size_t k = 0;  // the first ready run of least cost (ties: the earlier one)
        if (options.order == RunOrder::cheapest)
          for (std::size_t j = 1; j < ready.size(); ++j)
            if (ready[j]->cost < ready[k]->cost) k = j;
        Run& r = *ready[k];
        Chain& c = *owner[k];
        ready.erase(ready.begin() + static_cast<std::ptrdiff_t>(k));
        owner.erase(owner.begin() + static_cast<std::ptrdiff_t>(k));
        running.push_back(spawn(options.engine, c, r));
        progress.event("start " + r.id + " " + c.campaign() + " " + c.point().label +
                       (r.iteration ? " iteration " + std::to_string(r.iteration) : "") +
                       (r.note.empty() ? "" : " (" + r.note + ")"));
        changed();
      }
    if (signals_seen > signalled) {  // first signal: TERM; second: KILL
      for (const Child& ch : running) kill(ch.pid, signals_seen == 1 ? SIGTERM : SIGKILL);
      if (signalled == 0) {
        progress.event("interrupted: stopping " + std::to_string(running.size()) +
                       " run(s); they checkpoint and resume next time");
        kill_at = Clock::now() + std::chrono::seconds(120);
      }
      signalled = signals_seen;
      ready.clear();
      owner.clear();
    }
    if (signalled && Clock::now() > kill_at)
      for (const Child& ch : running) kill(ch.pid, SIGKILL);

    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (std::size_t i = 0; i < running.size();) {
      Child& ch = running[i];
      int wstatus = 0;
      if (waitpid(ch.pid, &wstatus, WNOHANG) != ch.pid) {
        read_progress(ch);
        ++i;
        continue;
      }
      const double seconds = std::chrono::duration<double>(Clock::now() - ch.start).count();
      ch.chain->finished(*ch.run, exit_status(wstatus));
      const double used = std::max(1.0, ch.share());  // of its estimate, as last read
      cost_known += ch.run->cost * (used - 1.0);
      cost_done += ch.run->cost * used;
      cost_done_here += ch.run->cost * (used - ch.prior_share());
      progress.event(event_line(*ch.run, *ch.chain, seconds));
      Chain* c = ch.chain;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      if (signals_seen == 0) collect_from(*c);
      changed();
    }
    CampaignStatus status = count(chains);
    // cost_over: the running runs' work beyond their estimates; cost_here: this invocation's.
    double cost_running = 0.0, cost_over = 0.0, cost_here = cost_done_here;
    for (const Child& ch : running) {
      const double seconds = std::chrono::duration<double>(Clock::now() - ch.start).count();
      status.running.push_back({ch.run->id, ch.chain->campaign() + " " + ch.chain->point().label,
                                ch.phase, ch.done, ch.total, seconds, ch.phase_eta()});
      const double share = ch.share();
      cost_running += ch.run->cost * share;
      cost_over += ch.run->cost * std::max(0.0, share - 1.0);
      cost_here += ch.run->cost * std::max(0.0, share - ch.prior_share());
    }
    status.waiting = static_cast<int>(ready.size());
    const double known = cost_known + cost_over;
    status.fraction = known > 0.0 ? (cost_done + cost_running) / known : 1.0;
    status.fraction_here = known > 0.0 ? cost_here / known : 1.0;
    progress.update(status);
  }
  progress.finish();
  return signals_seen == 0;
}

}  // namespace densus::campaign
