// densus_export: the summaries of one or many result files as one TSV table, one row per
// point, for analysis/ and figures/. Usage: densus_export FILE.h5... > points.tsv
//
// Columns (all dimensionless, units rho = P = d = 1): point (file), I_over_J (imposed),
// then for each observable its block-averaged mean and standard error `<name>_err`:
// I (inertial number, measured), J (viscous number), K (= J + alpha I^2, alpha from the run),
// stokes (I^2/J; -1 when dry), phi (volume fraction of the central band), mu (tau^p/P^p),
// shear_rate, pressure (P^p of the band), wall_pressure (the top wall's load: in a steady state
// momentum balance makes the two equal), contacts (per grain), sliding (fraction); the
// fractions of the dissipated power frac_contacts, frac_drag (drag + Archimedes),
// frac_lubrication, frac_fluid (0 for a term the run did not have); then alpha, status,
// n_grains, seed, and the run's cost: wall_seconds, steps, particle_steps (steps x bulk
// grains), and replicate_of: a hash of
// every run parameter but the seed and the bookkeeping ones (output, start_from, threads,
// checkpoint_seconds), equal exactly for the replicates of one point (analysis/flow_points.hpp).
// --param=KEY (repeatable) appends the run parameter KEY as it was given (e.g. kn,
// dt_fraction). A file without a complete summary is an error naming it.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/h5.hpp"

namespace {
/// replicate_of (see above): FNV-1a over "name=value\n" of the parameters `names` (sorted).
std::string replicate_key(const densus::H5Reader& h5, const std::vector<std::string>& names) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const std::string& name : names) {
    if (name == "seed" || name == "output" || name == "start_from" || name == "threads" ||
        name == "checkpoint_seconds")
      continue;
    for (char ch : name + "=" + h5.attr_string("parameters", name) + "\n")
      hash = (hash ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace densus;
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: densus_export [--param=KEY]... FILE.h5... > points.tsv\n");
    return argc < 2 ? 2 : 0;
  }
  std::vector<std::string> params, files;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg.rfind("--param=", 0) == 0)
      params.push_back(arg.substr(8));
    else
      files.push_back(arg);
  }
  const std::vector<std::pair<const char*, const char*>> columns = {
      {"I", "inertial_number"}, {"J", "viscous_number"}, {"K", "K"},
      {"stokes", "stokes_number"}, {"phi", "phi"}, {"mu", "mu"},
      {"shear_rate", "shear_rate"}, {"pressure", "pressure"},
      {"wall_pressure", "cell.normal_stress_top"},
      {"contacts", "contacts_per_grain"}, {"sliding", "sliding_fraction"},
      {"frac_contacts", "fraction_contacts"}, {"frac_drag", "fraction_drag"},
      {"frac_lubrication", "fraction_lubrication"}, {"frac_fluid", "fraction_fluid"}};
  // Absent when the run had no such term (dry: no St, no drag): written as documented.
  auto optional_value = [](const std::string& name) -> const char* {
    if (name == "stokes_number") return "\t-1\t0";
    if (name.rfind("fraction_", 0) == 0) return "\t0\t0";
    return nullptr;
  };
  std::string out = "# densus_export: one row per point; units rho = P = d = 1; <x>_err is the "
                    "block-averaging standard error of <x>\npoint\tI_over_J";
  for (const auto& [col, name] : columns) out += std::string("\t") + col + "\t" + col + "_err";
  out += "\talpha\tstatus\tn_grains\tseed\twall_seconds\tsteps\tparticle_steps\treplicate_of";
  for (const std::string& key : params) out += "\t" + key;
  out += "\n";
  try {
    for (const std::string& file : files) {
      const char* path = file.c_str();
      const H5Reader h5(path);
      if (!h5.exists("summary") || h5.attr_int64("/", "complete") != 1)
        throw std::runtime_error(std::string(path) + ": no complete summary");
      char buf[64];
      out += path;
      out += "\t" + h5.attr_string("parameters", "I_over_J");
      for (const auto& [col, name] : columns) {
        const std::string g = std::string("summary/") + name;
        if (!h5.exists(g)) {
          if (const char* fill = optional_value(name)) {
            out += fill;
            continue;
          }
          throw std::runtime_error(std::string(path) + ": summary lacks '" + name + "'");
        }
        std::snprintf(buf, sizeof buf, "\t%.10g\t%.6g", h5.attr_double(g, "mean"),
                      h5.attr_double(g, "stderr"));
        out += buf;
      }
      out += "\t" + h5.attr_string("parameters", "alpha") + "\t" +
             h5.attr_string("summary", "status") + "\t" +
             h5.attr_string("parameters", "n_grains") + "\t" +
             h5.attr_string("parameters", "seed");
      const std::int64_t steps = h5.attr_int64("run", "steps");
      std::snprintf(buf, sizeof buf, "\t%.4g\t%lld\t%.6g", h5.attr_double("run", "wall_seconds"),
                    static_cast<long long>(steps),
                    static_cast<double>(steps) *
                        std::stod(h5.attr_string("parameters", "n_grains")));
      out += buf;
      std::vector<std::string> names = h5.attr_names("parameters");
      std::sort(names.begin(), names.end());
      out += "\t" + replicate_key(h5, names);
      for (const std::string& key : params) {
        if (!std::binary_search(names.begin(), names.end(), key))
          throw std::runtime_error(file + ": no parameter '" + key + "'");
        out += "\t" + h5.attr_string("parameters", key);
      }
      out += "\n";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_export: %s\n", e.what());
    return 1;
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}
