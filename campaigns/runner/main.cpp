// densus_campaign: runs campaign files (campaigns/*.toml) point by point through densus_run.
//   densus_campaign FILE... --tier quick|paper [--jobs N] [--results DIR] [--dry-run]
//                   [--slurm [--sbatch-arg ARG]...] [--engine PATH] [--status-every S]
//                   [--order cheapest|file]
// Results: DIR/<campaign>/<tier>/<id>.h5 and <id>.log, and manifest.tsv (default DIR: results).
// Exit status: 0 all done; 1 a point failed; 2 bad input or usage (nothing started);
// 130 interrupted.
#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "campaigns/runner/manifest.hpp"
#include "campaigns/runner/parse.hpp"
#include "campaigns/runner/progress.hpp"
#include "campaigns/runner/scheduler.hpp"
#include "campaigns/runner/slurm.hpp"

namespace fs = std::filesystem;
using namespace densus;
using namespace densus::campaign;

namespace {

struct Options {
  std::vector<std::string> files, sbatch_args;
  std::string tier, results = "results", engine;
  int jobs = 0;
  double status_every = 30.0;  ///< seconds between status lines when stdout is not a terminal
  bool dry_run = false, slurm = false;
  RunOrder order = RunOrder::cheapest;
};

const char* usage =
    "usage: densus_campaign FILE... --tier TIER [--jobs N] [--results DIR] [--dry-run]\n"
    "                       [--slurm [--sbatch-arg ARG]...] [--engine PATH] [--status-every S]\n"
    "                       [--order cheapest|file]\n"
    "  --tier       which tier of the files to run (each file says what its tiers are)\n"
    "  --jobs       points run at once (default: the cores available)\n"
    "  --results    results root; a file's runs go to DIR/<file stem>/<tier>/ (default results)\n"
    "  --dry-run    list what would run and its estimated cost; start nothing\n"
    "  --slurm      write an sbatch job array of the runs ready now and submit it\n"
    "  --sbatch-arg extra argument for sbatch (repeatable), e.g. --sbatch-arg=--partition=debug\n"
    "  --engine     densus_run to use (default: the one beside densus_campaign)\n"
    "  --status-every S  seconds between status lines when the output is not a terminal\n"
    "               (default 30)\n"
    "  --order      which ready run starts first: the cheapest by its estimated cost (default;\n"
    "               an interrupted long tier keeps the most points), or the files' order\n";

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i], value;
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos)
      value = a.substr(eq + 1), a = a.substr(0, eq);
    auto take = [&]() -> std::string {
      if (!value.empty()) return value;
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--tier")
      o.tier = take();
    else if (a == "--jobs")
      o.jobs = std::stoi(take());
    else if (a == "--results")
      o.results = take();
    else if (a == "--engine")
      o.engine = take();
    else if (a == "--status-every")
      o.status_every = std::stod(take());
    else if (a == "--sbatch-arg")
      o.sbatch_args.push_back(take());
    else if (a == "--order") {
      const std::string v = take();
      if (v != "cheapest" && v != "file")
        throw std::invalid_argument("--order must be cheapest or file, not '" + v + "'");
      o.order = v == "cheapest" ? RunOrder::cheapest : RunOrder::file;
    } else if (a == "--dry-run")
      o.dry_run = true;
    else if (a == "--slurm")
      o.slurm = true;
    else if (a == "--help" || a == "-h")
      std::printf("%s", usage), std::exit(0);
    else if (a.rfind("--", 0) == 0)
      throw std::invalid_argument("unknown option " + a);
    else
      o.files.push_back(a);
  }
  if (o.files.empty()) throw std::invalid_argument("no campaign file given");
  if (o.tier.empty()) throw std::invalid_argument("--tier is required (e.g. --tier quick)");
  if (o.jobs < 0) throw std::invalid_argument("--jobs must be >= 1");
  if (!(o.status_every > 0.0)) throw std::invalid_argument("--status-every must be > 0");
  if (o.jobs == 0) {
    cpu_set_t set;
    o.jobs = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
  }
  if (o.engine.empty())
    o.engine = (fs::read_symlink("/proc/self/exe").parent_path() / "densus_run").string();
  return o;
}

std::string describe(const Run& r, const Chain& c) {
  char buf[160];
  const RunParams& p = r.params;
  std::snprintf(buf, sizeof buf, "I/J=%-8g I=%-10.4g K=%-10.4g seed=%-3lld", p.I_over_J,
                p.inertial_number, K_of(p.inertial_number, p.I_over_J, p.alpha),
                static_cast<long long>(p.seed));
  return r.id + "  " + c.campaign() + "  " + buf + "  " + c.point().label;
}

/// --dry-run: what would run now, with its estimated cost. Writes nothing.
int dry_run(std::vector<Chain>& chains) {
  const StepCosts costs = chains.empty() ? StepCosts{} : chains.front().costs();
  double total = 0.0, seconds = 0.0;
  int to_run = 0;
  for (Chain& c : chains) {
    Run* r = c.next();
    for (const Run& done : c.runs())
      if (done.status == "skipped") std::printf("reuse  %s\n", describe(done, c).c_str());
    if (!r && c.waiting()) {  // a continuation: starts once the point before it is done
      ++to_run;
      const double t = estimated_seconds(c.point().params, costs);
      total += estimated_particle_steps(c.point().params);
      seconds += t;
      std::printf("later  %s  %s  ~%s (continues from I=%g)\n", c.campaign().c_str(),
                  c.point().label.c_str(), Progress::duration(t).c_str(),
                  c.predecessor()->point().params.inertial_number);
      continue;
    }
    if (!r) continue;
    ++to_run;
    const double t = r->cost;
    total += estimated_particle_steps(r->params);
    seconds += t;
    std::printf("run    %s  ~%s%s\n", describe(*r, c).c_str(), Progress::duration(t).c_str(),
                c.point().control == Control::phi_target ? " (first of a phi search)" : "");
  }
  std::printf(
      "%d run(s) to start, ~%.3g particle-steps at the strain caps, ~%s of one core (at "
      "%s)\n",
      to_run, total, Progress::duration(seconds).c_str(), costs.describe().c_str());
  return 0;
}

/// One runner per results directory: a second one would run the same points twice.
void lock_result_dirs(const std::vector<Chain>& chains) {
  std::set<std::string> dirs;
  for (const Chain& c : chains) dirs.insert(c.dir());
  for (const std::string& d : dirs) {
    fs::create_directories(d);
    const int fd = open((fs::path(d) / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0 || flock(fd, LOCK_EX | LOCK_NB) != 0)  // held until the runner exits
      throw std::runtime_error("another densus_campaign is running on " + d);
  }
}

void write_manifests(const std::vector<Chain>& chains) {
  std::set<std::string> dirs;
  for (const Chain& c : chains) dirs.insert(c.dir());
  for (const std::string& d : dirs) write_manifest(d, chains);
}

int submit(std::vector<Chain>& chains, const Options& o) {
  std::vector<Run*> runs;
  for (Chain& c : chains)
    if (Run* r = c.next()) runs.push_back(r);
  if (runs.empty()) {
    write_manifests(chains);
    std::printf("nothing to submit: every point is done\n");
    return 0;
  }
  const SlurmJob job = submit_slurm({runs.begin(), runs.end()}, o.engine,
                                    (fs::path(o.results) / "slurm").string(), o.sbatch_args);
  for (Run* r : runs) {
    r->status = "submitted";
    r->note = "slurm job " + job.job_id;
  }
  write_manifests(chains);
  std::printf("submitted %zu run(s) as Slurm job array %s (%s)\n", runs.size(), job.job_id.c_str(),
              job.script.c_str());
  return 0;
}

/// Every file parsed and every point resolved, or InputError listing every problem.
std::vector<Chain> load(const Options& o) {
  std::vector<Campaign> campaigns;
  std::string errors;
  for (const std::string& f : o.files) {
    try {
      campaigns.push_back(parse_campaign(f, o.tier));
    } catch (const InputError& e) {
      errors += std::string(errors.empty() ? "" : "\n") + e.what();
    }
  }
  if (!errors.empty()) throw InputError(errors);
  std::map<std::string, std::string> file_of;  // campaign name -> file: one directory each
  for (const Campaign& c : campaigns) {
    if (file_of.count(c.name))
      throw InputError(c.file + ": same name as " + file_of[c.name] + " (both write to " +
                       (fs::path(o.results) / c.name).string() + ")");
    file_of[c.name] = c.file;
  }
  // The costs per particle-step measured by every tier's finished runs of these campaigns.
  std::vector<std::string> result_dirs;
  for (const Campaign& c : campaigns) {
    std::error_code ec;
    for (const auto& tier : fs::directory_iterator(fs::path(o.results) / c.name, ec))
      result_dirs.push_back(tier.path().string());
  }
  const StepCosts costs = measured_step_costs(result_dirs);
  std::vector<Chain> chains;
  for (Point& p : resolve_points(campaigns)) {
    const std::string name = fs::path(p.file).stem().string();
    chains.emplace_back(std::move(p), name, (fs::path(o.results) / name / o.tier).string(),
                        costs);
  }
  link_continuations(chains);
  if (access(o.engine.c_str(), X_OK) != 0)
    throw InputError("no densus_run at " + o.engine + " (build it, or pass --engine)");
  return chains;
}
}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<Chain> chains;
  try {
    o = parse_options(argc, argv);
    chains = load(o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\ndensus_campaign: bad input, nothing was started\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_campaign: %s\n%s", e.what(), usage);
    return 2;
  }

  try {
    if (o.dry_run) return dry_run(chains);
    lock_result_dirs(chains);
    if (o.slurm) return submit(chains, o);
    std::string title;
    for (const std::string& f : o.files)
      title += (title.empty() ? "" : "+") + fs::path(f).stem().string();
    Progress progress(stdout, isatty(fileno(stdout)), title + "/" + o.tier, o.status_every);
    if (!chains.empty()) progress.event("estimates at " + chains.front().costs().describe());
    const bool complete =
        run_chains(chains, {o.engine, o.jobs, o.order}, progress,
                   [&] { write_manifests(chains); });
    write_manifests(chains);
    int failed = 0;
    for (const Chain& c : chains) failed += c.failed();
    if (!complete) {
      std::printf("interrupted: rerun the same command to resume\n");
      return 130;
    }
    std::printf("%zu point(s), %d failed; manifest(s) in %s/<campaign>/%s/manifest.tsv\n",
                chains.size(), failed, o.results.c_str(), o.tier.c_str());
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_campaign: %s\n", e.what());
    return 1;
  }
}
