#include "campaigns/runner/slurm.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "campaigns/runner/scheduler.hpp"

namespace densus::campaign {

namespace {
namespace fs = std::filesystem;

/// Single-quoted for bash.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs argv, returns (exit status, stdout + stderr).
std::pair<int, std::string> capture(const std::vector<std::string>& args) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipefd[1], 1);
    dup2(pipefd[1], 2);
    close(pipefd[0]);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(pipefd[1]);
  std::string out;
  char buf[1024];
  ssize_t n;
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 1, out};
}
}  // namespace

std::string write_sbatch_script(const std::vector<const Run*>& runs, const std::string& engine,
                                const std::string& slurm_dir) {
  fs::create_directories(slurm_dir);
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&t));
  const fs::path script = fs::absolute(fs::path(slurm_dir) / (std::string(stamp) + ".sbatch"));
  std::ofstream out(script);
  out << "#!/bin/bash\n"
      << "#SBATCH --job-name=densus\n"
      << "#SBATCH --array=0-" << runs.size() - 1 << "\n"
      << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
      << "#SBATCH --output=" << (fs::absolute(slurm_dir) / "%A_%a.out").string() << "\n"
      << "# Written by densus_campaign: one task per campaign run; each writes <id>.h5 and\n"
      << "# appends to <id>.log, exactly as a local run. scancel sends SIGTERM: the run\n"
      << "# checkpoints and resumes when the campaign is run again.\n"
      << "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}\n"
      << "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    RunParams p = runs[i]->params;
    p.output = fs::absolute(p.output).string();
    if (!p.start_from.empty()) p.start_from = fs::absolute(p.start_from).string();
    fs::create_directories(fs::path(p.output).parent_path());
    out << "  " << i << ")  # " << runs[i]->id << "\n    exec";
    for (const std::string& a :
         engine_arguments(fs::absolute(engine).string(), p, runs[i]->campaign))
      out << " " << quoted(a);
    out << " >> " << quoted(fs::absolute(runs[i]->log).string()) << " 2>&1 ;;\n";
  }
  out << "esac\necho \"densus: no task $SLURM_ARRAY_TASK_ID in this array\" >&2\nexit 2\n";
  return script.string();
}

SlurmJob submit_slurm(const std::vector<const Run*>& runs, const std::string& engine,
                      const std::string& slurm_dir, const std::vector<std::string>& sbatch_args) {
  SlurmJob job;
  job.script = write_sbatch_script(runs, engine, slurm_dir);
  std::vector<std::string> args = {"sbatch", "--parsable"};
  args.insert(args.end(), sbatch_args.begin(), sbatch_args.end());
  args.push_back(job.script);
  auto [status, out] = capture(args);
  if (status != 0)
    throw std::runtime_error("sbatch failed (status " + std::to_string(status) + "): " + out);
  job.job_id = out.substr(0, out.find_first_of(";\n"));
  return job;
}

}  // namespace densus::campaign
