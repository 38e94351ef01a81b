#include "campaigns/runner/chain.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "campaigns/runner/identity.hpp"
#include "engine/run.hpp"

namespace densus::campaign {

namespace {
/// I rounded to 4 significant digits, so ids and logs carry readable numbers.
double round_sig(double x) {
  const double scale = std::pow(10.0, 3 - std::floor(std::log10(x)));
  return std::round(x * scale) / scale;
}
}  // namespace

Chain::Chain(Point point, std::string campaign, std::string dir, StepCosts costs)
    : point_(std::move(point)),
      campaign_(std::move(campaign)),
      dir_(std::move(dir)),
      costs_(costs) {
  if (point_.control == Control::phi_target)
    search_.emplace(point_.phi_target, point_.phi_tolerance, point_.phi_max_runs,
                    point_.params.inertial_number, point_.phi_slope);
}

Run Chain::make_run(double inertial_number) {
  Run r;
  r.params = point_.params;
  r.campaign = point_.file;
  r.params.inertial_number = inertial_number;
  std::set<std::string> keys = point_.explicit_keys;
  if (predecessor_ && !predecessor_->runs().empty()) {
    r.params.start_from = state_path(predecessor_->runs().back().params);
    keys.insert("start_from");
  }
  if (search_) {
    r.iteration = static_cast<int>(runs_.size()) + 1;
    if (!runs_.empty() && std::filesystem::exists(state_path(runs_.back().params))) {
      r.params.start_from = state_path(runs_.back().params);
      keys.insert("start_from");
    }
  }
  r.id = hash_id(identity_text(r.params, keys));
  r.params.output = (std::filesystem::path(dir_) / (r.id + ".h5")).string();
  r.log = (std::filesystem::path(dir_) / (r.id + ".log")).string();
  r.cost = estimated_seconds(r.params, costs_);
  return r;
}

bool Chain::record_phi(Run& run) {
  run.phi = summary_phi(run.params.output);
  if (!search_) return true;  // a fixed point: phi only for the manifest
  if (!run.phi) return false;
  search_->record(run.params.inertial_number, *run.phi);
  return true;
}

Run* Chain::next() {
  if (waiting()) return nullptr;
  if (predecessor_ && predecessor_->failed() && !over_) {
    runs_.push_back(make_run(point_.params.inertial_number));
    runs_.back().status = "failed";
    runs_.back().note = "not started: the point it continues from (" +
                        predecessor_->point().label + ") failed";
    over_ = failed_ = true;
    return nullptr;
  }
  while (!busy_ && !over_) {
    std::optional<double> I;
    if (search_)
      I = search_->next();
    else if (runs_.empty())
      I = point_.params.inertial_number;
    if (!I) {
      over_ = true;
      failed_ = search_ && !search_->converged();
      break;
    }
    runs_.push_back(make_run(search_ ? round_sig(*I) : *I));
    Run& r = runs_.back();
    const ResultCheck check = check_result(r.params.output, r.params);
    if (!check.reusable) {
      r.note = check.reason;
      busy_ = true;
      return &r;
    }
    r.status = "skipped";
    r.git_version = check.git_version;
    if (!record_phi(r)) {
      r.note = "result has no /summary/phi (the central-band phi) to search on";
      over_ = failed_ = true;
    }
  }
  return nullptr;
}

void Chain::finished(Run& run, int exit_status) {
  busy_ = false;
  if (exit_status != 0) {
    run.status = exit_status == 130 || exit_status == 128 + 15 || exit_status == 128 + 2
                     ? "interrupted"
                     : "failed";
    run.note = "densus_run exit status " + std::to_string(exit_status) + ", see " + run.log;
    over_ = true;
    failed_ = run.status == "failed";  // an interrupted run resumes next time: not a failure
    return;
  }
  const ResultCheck check = check_result(run.params.output, run.params);
  run.git_version = check.git_version;
  if (!check.reusable) {
    run.status = "failed";
    run.note = "densus_run succeeded but " + check.reason;
    over_ = failed_ = true;
    return;
  }
  run.status = "done";
  run.note.clear();
  if (!record_phi(run)) {
    run.note = "result has no /summary/phi (the central-band phi) to search on";
    over_ = failed_ = true;
  }
}

void link_continuations(std::vector<Chain>& chains) {
  std::map<std::string, std::vector<Chain*>> sequences;  // by continuation_sequence
  for (Chain& c : chains)
    if (c.point().continues_from_higher_I)
      sequences[continuation_sequence(c.point())].push_back(&c);
  for (auto& [key, seq] : sequences) {
    std::sort(seq.begin(), seq.end(), [](const Chain* a, const Chain* b) {
      return a->point().params.inertial_number > b->point().params.inertial_number;
    });
    for (std::size_t i = 1; i < seq.size(); ++i) {
      seq[i]->predecessor_ = seq[i - 1];
      seq[i - 1]->successor_ = seq[i];
    }
  }
}

std::string Chain::outcome() const {
  std::ostringstream s;
  if (!search_) {
    s << (runs_.empty() ? "nothing to do" : runs_.back().status);
    return s.str();
  }
  const auto& it = search_->iterates();
  if (search_->converged())
    s << "converged: phi = " << it.back().phi << " at I = " << it.back().inertial_number;
  else if (!it.empty())
    s << "not converged: last phi = " << it.back().phi << " at I = " << it.back().inertial_number;
  else
    s << "no measurement (" << (runs_.empty() ? "no run" : runs_.back().note) << ")";
  s << " after " << it.size() << " run(s), target " << point_.phi_target << " +- "
    << point_.phi_tolerance;
  return s.str();
}

}  // namespace densus::campaign
