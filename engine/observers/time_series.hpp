#pragma once
// Time series of the wall loads and of the state, one sample per `sample_strain`.
// Wall loads fluctuate strongly over short windows (PHYSICS-NOTES), so every sample is the
// mean over all the steps of its interval, not an instantaneous value.
#include <map>
#include <string>
#include <vector>

namespace densus {

struct Scene;
class ContactForces;
struct StepPipeline;

class TimeSeries {
 public:
  /// Accumulates the current step into the running interval.
  void accumulate(const Scene& s, const ContactForces& contacts, const StepPipeline& pipeline);
  /// Closes the interval: appends one sample of every column (means over the interval).
  void sample(const Scene& s);
  std::size_t size() const { return columns_.empty() ? 0 : columns_.begin()->second.size(); }
  const std::map<std::string, std::vector<double>>& columns() const { return columns_; }
  const std::vector<double>& column(const std::string& name) const { return columns_.at(name); }
  /// Units and meaning of every column, for the result file.
  static const std::map<std::string, std::string>& docs();
  /// Unit and meaning of one column (power columns included).
  static std::string doc(const std::string& name);
  /// Restores the columns saved by a checkpoint (taken at a sample boundary).
  void restore(std::map<std::string, std::vector<double>> columns) {
    columns_ = std::move(columns);
    sums_.clear();
    steps_ = 0;
  }

 private:
  std::map<std::string, std::vector<double>> columns_;
  std::map<std::string, double> sums_;
  long steps_ = 0;
  double bulk_area_ = 0.0;
  std::vector<std::string> term_keys_;
};

}  // namespace densus
