// densus_e_independent: the frictionless points that do not depend on the restitution, for
// the Fig. 2 inset (analysis/restitution_pairs.hpp).
//
//   densus_e_independent --points ALL.tsv --out KEPT.tsv [--pairs PAIRS.tsv] [options]
//
// ALL.tsv: densus_export --param=restitution --param=inertial_number of the runs at every e.
// KEPT.tsv: the rows of ALL.tsv (every e) of the points found independent of e, unchanged.
// PAIRS.tsv: one row per point, its restitutions, largest differences and verdict.
// Exit status: 0; 1 on an input error or when no point is independent of e; 2 on a usage error.
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/restitution_pairs.hpp"
#include "analysis/table.hpp"
#include "engine/version.hpp"

namespace da = densus::analysis;

namespace {
const char* const usage =
    "usage: densus_e_independent --points FILE --out FILE [--pairs FILE] [options]\n"
    "  --points FILE         densus_export table with restitution and inertial_number columns\n"
    "  --out FILE            the rows of the points that do not depend on e\n"
    "  --pairs FILE          every point's comparison across its restitutions\n"
    "  --z X                 agreement within X combined standard errors (default 2)\n"
    "  --phi-unresolved X, --mu-unresolved X   or within these (default 0.002, 0.01)\n"
    "  --phi-resolution X, --mu-resolution X   larger combined errors cannot tell: undecided\n"
    "                        (default 0.01, 0.03)\n"
    "  --max-imbalance X     |P_band / P_wall - 1| above X: not steady (default 0.1)\n";
}  // namespace

int main(int argc, char** argv) {
  std::string points, out, pairs;
  da::RestitutionCriteria criteria;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") return std::printf("%s", usage), 0;
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      const std::string v = argv[++i];
      double x = 0.0;
      const bool number = da::parse_finite_double(v, x) && x > 0.0;
      if (flag == "--points")
        points = v;
      else if (flag == "--out")
        out = v;
      else if (flag == "--pairs")
        pairs = v;
      else if (!number && (flag == "--z" || flag.ends_with("-resolution") ||
                           flag.ends_with("-unresolved") || flag == "--max-imbalance"))
        throw std::invalid_argument(flag + " needs a positive number, not '" + v + "'");
      else if (flag == "--z")
        criteria.z = x;
      else if (flag == "--phi-unresolved")
        criteria.phi_unresolved = x;
      else if (flag == "--mu-unresolved")
        criteria.mu_unresolved = x;
      else if (flag == "--phi-resolution")
        criteria.phi_resolution = x;
      else if (flag == "--mu-resolution")
        criteria.mu_resolution = x;
      else if (flag == "--max-imbalance")
        criteria.max_imbalance = x;
      else
        throw std::invalid_argument("unknown option " + flag);
    }
    if (points.empty() || out.empty()) throw std::invalid_argument("--points and --out are needed");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_e_independent: %s\n%s", e.what(), usage);
    return 2;
  }

  try {
    const da::Table table = da::Table::read(points);
    const auto compared = da::compare_restitutions(table, criteria);
    std::vector<std::vector<std::string>> kept, rows;
    int independent = 0;
    for (const auto& p : compared) {
      std::string es;
      for (double e : p.e) es += (es.empty() ? "" : ",") + da::format_number(e);
      std::printf("I/J = %-8g I = %-10g e = %-8s contacts >= %-5.2f %s\n", p.I_over_J, p.imposed_I,
                  es.c_str(), p.min_contacts, p.verdict.c_str());
      rows.push_back({da::format_number(p.I_over_J), da::format_number(p.imposed_I),
                      da::format_number(p.n_grains), es, da::format_number(p.max_dphi),
                      da::format_number(p.max_dphi_sigma), da::format_number(p.max_dmu),
                      da::format_number(p.max_dmu_sigma), da::format_number(p.min_contacts),
                      p.independent ? "1" : "0", p.verdict});
      if (!p.independent) continue;
      ++independent;
      for (std::size_t r : p.rows) {
        std::vector<std::string> cells;
        for (const std::string& c : table.column_names()) cells.push_back(table.cell(r, c));
        kept.push_back(cells);
      }
    }
    const std::string how = "z = " + da::format_number(criteria.z) + ", unresolved phi " +
                            da::format_number(criteria.phi_unresolved) + ", mu " +
                            da::format_number(criteria.mu_unresolved) + ", resolution phi " +
                            da::format_number(criteria.phi_resolution) + ", mu " +
                            da::format_number(criteria.mu_resolution) + ", max imbalance " +
                            da::format_number(criteria.max_imbalance);
    const std::string head = std::string("densus_e_independent ") + densus::git_version() + " on " +
                             points + " (" + how + ")";
    if (!pairs.empty())
      da::write_table(
          pairs, {head, "one row per point: its restitutions compared"},
          {"I_over_J", "inertial_number", "n_grains", "restitutions", "max_dphi", "max_dphi_sigma",
           "max_dmu", "max_dmu_sigma", "min_contacts", "independent", "verdict"},
          rows);
    std::printf("%d of %zu point(s) independent of e\n", independent, compared.size());
    if (independent == 0) {
      std::fprintf(stderr, "densus_e_independent: no point of %s is independent of e\n",
                   points.c_str());
      return 1;
    }
    da::write_table(out, {head, "the rows of the points that do not depend on e"},
                    table.column_names(), kept);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_e_independent: %s\n", e.what());
    return 1;
  }
}
