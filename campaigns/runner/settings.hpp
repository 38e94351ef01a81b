#pragma once
// What a campaign file says, as plain data: settings (key -> engine-ready text, with the line
// it came from), and the points of one tier after grids are expanded. Bad input of any kind
// is an InputError whose message already names the file, the line and the key.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace densus::campaign {

/// One value from the file, as the text densus_run would receive, and where it was written.
struct Setting {
  std::string text;  ///< canonical text: integers as is, reals by shortest round trip, bools 1/0
  int line = 0;      ///< line of the key in the campaign file
};
using Settings = std::map<std::string, Setting>;

/// One point of a tier: [defaults] < [tiers.<tier>] < the [[points]] entry or grid node.
struct PointSpec {
  std::string file;   ///< the campaign file
  std::string label;  ///< "[[points]] #2" or "[[grids]] #1 (I_over_J=10, inertial_number=0.01)"
  int line = 0;       ///< line of the [[points]] / [[grids]] header
  Settings settings;
};

/// A parsed campaign file, restricted to one tier.
struct Campaign {
  std::string file, name, tier;  ///< name: the file's stem ("fig1")
  std::string text;              ///< the file itself, for provenance
  std::vector<PointSpec> points;
};

/// Bad input; what() lists every problem found, one per line.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Collects problems as "file:line: key: message" and throws them together.
class Errors {
 public:
  void add(const std::string& file, int line, const std::string& key, const std::string& what);
  bool empty() const { return lines_.empty(); }
  /// Throws InputError with every collected line, if any.
  void throw_if_any() const;

 private:
  std::vector<std::string> lines_;
};

}  // namespace densus::campaign
