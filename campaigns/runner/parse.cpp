#include "campaigns/runner/parse.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaigns/runner/keys.hpp"

namespace densus::campaign {

namespace {

constexpr double max_points = 1e4;  ///< points of one tier after grids are expanded

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string real_text(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

std::string type_name(const toml::node& v) {
  if (v.is_string()) return "a string";
  if (v.is_integer()) return "an integer";
  if (v.is_floating_point()) return "a real number";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_table()) return "a table";
  return "a date or time";
}

/// The engine-ready text of a scalar of type `type` in `text`; returns an error or "".
std::string scalar_text(const toml::node& v, KeyType type, std::string& text) {
  const std::string got = "got " + type_name(v);
  switch (type) {
    case KeyType::real: {
      double d = 0.0;
      if (auto i = v.value_exact<std::int64_t>())
        d = static_cast<double>(*i);
      else if (auto x = v.value_exact<double>())
        d = *x;
      else
        return "expects a number, " + got;
      text = real_text(d);
      return std::isfinite(d) ? "" : "must be finite";
    }
    case KeyType::integer:
      if (auto i = v.value_exact<std::int64_t>())
        text = std::to_string(*i);
      else if (auto b = v.value_exact<bool>())
        text.assign(1, *b ? '1' : '0');
      else
        return "expects an integer, " + got;
      return "";
    case KeyType::text:
      if (auto s = v.value_exact<std::string>())
        text = *s;
      else
        return "expects a string, " + got;
      return "";
    default:
      return "is not a scalar key";
  }
}

enum class Scope { defaults, tier, point, grid };

struct Entry {  // a [[points]] or [[grids]] table after reading
  Settings scalars;
  std::vector<std::pair<std::string, std::vector<Setting>>> axes;  // grids only
  std::vector<std::string> tiers;                                  // empty: every tier
  int line = 0;
};

class Reader {
 public:
  Reader(std::string file, std::vector<std::string> tier_names)
      : file_(std::move(file)), tier_names_(std::move(tier_names)) {}
  Errors errors;

  Entry read(const toml::table& t, Scope scope) {
    Entry e;
    e.line = line_of(t);
    for (auto&& [k, v] : t)
      read_key(std::string(k.str()), static_cast<int>(k.source().begin.line), v, scope, e);
    return e;
  }

 private:
  void read_key(const std::string& key, int line, const toml::node& v, Scope scope, Entry& e) {
    const KeyInfo info = key_info(key);
    const bool in_point = scope == Scope::point || scope == Scope::grid;
    if (info.type == KeyType::unknown)
      return errors.add(file_, line, key, "unknown key (did you mean '" + nearest_key(key) + "'?)");
    if (key == "output")
      return errors.add(file_, line, key,
                        "is chosen by the runner (results/<campaign>/<tier>/<id>.h5)");
    if (info.point_only && !in_point)
      return errors.add(file_, line, key,
                        std::string(key == "I_over_J" || key == "inertial_number" || key == "K" ||
                                            key == "phi_target"
                                        ? "is a control number"
                                        : "is a setting of a point") +
                            ": give it in [[points]] or [[grids]]");
    if (info.type == KeyType::text_list) return read_tiers(key, line, v, e);
    if (const toml::array* a = v.as_array()) {
      if (scope != Scope::grid)
        return errors.add(file_, line, key, "arrays (axes) belong in [[grids]], not here");
      std::vector<Setting> values;
      for (const toml::node& x : *a) {
        std::string text;
        if (const std::string error = scalar_text(x, info.type, text); !error.empty())
          return errors.add(file_, line, key, "element " + error);
        values.push_back({text, line});
      }
      if (values.empty()) return errors.add(file_, line, key, "an axis needs at least one value");
      e.axes.emplace_back(key, std::move(values));
      return;
    }
    std::string text;
    if (const std::string error = scalar_text(v, info.type, text); !error.empty())
      return errors.add(file_, line, key, error);
    e.scalars[key] = {text, line};
  }

  void read_tiers(const std::string& key, int line, const toml::node& v, Entry& e) {
    const toml::array* a = v.as_array();
    if (!a) return errors.add(file_, line, key, "expects an array of tier names");
    for (const toml::node& x : *a) {
      auto name = x.value_exact<std::string>();
      if (!name) return errors.add(file_, line, key, "expects tier names (strings)");
      if (std::find(tier_names_.begin(), tier_names_.end(), *name) == tier_names_.end())
        return errors.add(file_, line, key,
                          "no tier '" + *name + "' in [tiers] (did you mean '" +
                              nearest_of(*name, tier_names_) + "'?)");
      e.tiers.push_back(*name);
    }
  }

  std::string file_;
  std::vector<std::string> tier_names_;
};

bool in_tier(const Entry& e, const std::string& tier) {
  return e.tiers.empty() || std::find(e.tiers.begin(), e.tiers.end(), tier) != e.tiers.end();
}

Settings merged(const Settings& base, const Settings& over) {
  Settings s = base;
  for (const auto& [k, v] : over) s[k] = v;
  return s;
}

/// Every node of a grid: the product of its axes (in key order, as TOML tables iterate; the
/// first axis varies slowest).
void expand_grid(const Entry& g, const std::string& label, std::vector<Settings>& nodes,
                 std::vector<std::string>& labels) {
  std::vector<std::size_t> index(g.axes.size(), 0);
  while (true) {
    Settings s = g.scalars;
    std::string where;
    for (std::size_t a = 0; a < g.axes.size(); ++a) {
      const auto& [key, values] = g.axes[a];
      s[key] = values[index[a]];
      where += (a ? ", " : "") + key + "=" + values[index[a]].text;
    }
    nodes.push_back(std::move(s));
    labels.push_back(label + (where.empty() ? "" : " (" + where + ")"));
    std::size_t a = g.axes.size();
    while (a > 0 && ++index[a - 1] == g.axes[a - 1].second.size()) index[--a] = 0;
    if (a == 0) return;
  }
}
}  // namespace

Campaign parse_campaign_text(const std::string& text, const std::string& file,
                             const std::string& tier) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    Errors errors;
    errors.add(file, static_cast<int>(e.source().begin.line), "",
               "TOML syntax: " + std::string(e.description()));
    errors.throw_if_any();
  }
  Campaign c;
  c.file = file;
  c.name = std::filesystem::path(file).stem().string();
  c.tier = tier;
  c.text = text;

  Errors top;
  const std::vector<std::string> sections = {"defaults", "tiers", "points", "grids"};
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    const int line = static_cast<int>(k.source().begin.line);
    if (std::find(sections.begin(), sections.end(), key) == sections.end())
      top.add(file, line, key,
              "unknown section (did you mean '" + nearest_of(key, sections) +
                  "'? engine keys go in [defaults])");
    else if ((key == "defaults" || key == "tiers") && !v.is_table())
      top.add(file, line, key, "expects a table: [" + key + "]");
    else if ((key == "points" || key == "grids") && !v.is_array_of_tables())
      top.add(file, line, key, "expects tables: [[" + key + "]]");
  }
  top.throw_if_any();

  std::vector<std::string> tier_names;
  const toml::table* tiers = root["tiers"].as_table();
  if (tiers)
    for (auto&& [k, v] : *tiers) {
      tier_names.emplace_back(k.str());
      if (!v.is_table())
        top.add(file, static_cast<int>(k.source().begin.line), std::string(k.str()),
                "a tier is a table: [tiers." + std::string(k.str()) + "]");
    }
  if (std::find(tier_names.begin(), tier_names.end(), tier) == tier_names.end()) {
    std::string known;
    for (const std::string& t : tier_names) known += (known.empty() ? "" : ", ") + t;
    top.add(file, tiers ? line_of(*tiers) : 0, "",
            "no tier '" + tier + "' (tiers here: " + (known.empty() ? "none" : known) + ")");
  }
  top.throw_if_any();

  Reader reader(file, tier_names);
  Settings defaults, tier_settings;
  if (const toml::table* d = root["defaults"].as_table())
    defaults = reader.read(*d, Scope::defaults).scalars;
  for (auto&& [k, v] : *tiers) {  // read every tier, so errors in any of them show
    const Settings s = reader.read(*v.as_table(), Scope::tier).scalars;
    if (k.str() == tier) tier_settings = s;
  }
  const Settings base = merged(defaults, tier_settings);

  for (const char* section : {"points", "grids"}) {
    const toml::array* list = root[section].as_array();
    if (!list) continue;
    const bool grid = std::string(section) == "grids";
    int number = 0;
    for (const toml::node& n : *list) {
      ++number;
      const Entry e = reader.read(*n.as_table(), grid ? Scope::grid : Scope::point);
      if (!in_tier(e, tier)) continue;
      const std::string label = "[[" + std::string(section) + "]] #" + std::to_string(number);
      double size = 1.0;  // counted before expanding: a few long axes multiply to millions
      for (const auto& axis : e.axes) size *= static_cast<double>(axis.second.size());
      if (static_cast<double>(c.points.size()) + size > max_points) {
        reader.errors.add(file, e.line, "",
                          label + " would bring tier '" + tier + "' to " +
                              real_text(static_cast<double>(c.points.size()) + size) +
                              " points; at most " + real_text(max_points));
        continue;
      }
      std::vector<Settings> nodes;
      std::vector<std::string> labels;
      expand_grid(e, label, nodes, labels);
      for (std::size_t i = 0; i < nodes.size(); ++i)
        c.points.push_back({file, labels[i], e.line, merged(base, nodes[i])});
    }
  }
  reader.errors.throw_if_any();
  if (c.points.empty()) {
    Errors none;
    none.add(file, 0, "", "tier '" + tier + "' has no points");
    none.throw_if_any();
  }
  return c;
}

Campaign parse_campaign(const std::string& file, const std::string& tier) {
  std::ifstream in(file);
  if (!in) {
    Errors errors;
    errors.add(
        file, 0, "",
        std::filesystem::exists(file) ? "cannot read the campaign file" : "no such campaign file");
    errors.throw_if_any();
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_campaign_text(text.str(), file, tier);
}

}  // namespace densus::campaign
