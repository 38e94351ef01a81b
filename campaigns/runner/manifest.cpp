#include "campaigns/runner/manifest.hpp"

#include <filesystem>
#include <fstream>

namespace densus::campaign {

namespace {
/// TSV cells hold no tabs or newlines.
std::string cell(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}
}  // namespace

void write_manifest(const std::string& dir, const std::vector<Chain>& chains) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = std::filesystem::path(dir) / "manifest.tsv";
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << "id\tpoint\titeration\tI_over_J\tinertial_number\tK\tphi_target\tseed\tstatus\tphi"
           "\tgit_version\tpath\tnote\n";
    out.precision(6);
    for (const Chain& c : chains) {
      if (c.dir() != dir) continue;
      const Point& pt = c.point();
      for (const Run& r : c.runs()) {
        const RunParams& p = r.params;
        std::string note = r.note;
        if (&r == &c.runs().back() && pt.control == Control::phi_target && c.over())
          note = c.outcome() + (note.empty() ? "" : "; " + note);
        out << r.id << '\t' << cell(pt.label) << '\t' << r.iteration << '\t' << p.I_over_J << '\t'
            << p.inertial_number << '\t' << K_of(p.inertial_number, p.I_over_J, p.alpha) << '\t';
        if (pt.control == Control::phi_target) out << pt.phi_target;
        out << '\t' << p.seed << '\t' << r.status << '\t';
        if (r.phi) out << *r.phi;
        out << '\t' << cell(r.git_version) << '\t' << cell(p.output) << '\t' << cell(note) << '\n';
      }
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace densus::campaign
