// Input robustness (issue 9): the campaign parser and the engine's key=value parser fed with
// mutated input, 10^5 campaign files and 10^5 key=value pairs from a fixed seed. Whatever the
// input, parsing ends (no crash, no hang, no allocation that fails) and either accepts it or
// throws the parser's own error, whose every line names the file (and the line and the key
// when there is one). An accepted campaign gives runs whose densus_run arguments the engine
// accepts again unchanged. The mutations start from the real campaigns/*.toml: byte flips,
// deletions, TOML-special characters, duplicated, removed and swapped lines, huge, tiny and
// non-finite numbers, negative counts, unknown keys and values of the wrong type.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "campaigns/runner/parse.hpp"
#include "campaigns/runner/point.hpp"
#include "campaigns/runner/scheduler.hpp"
#include "engine/io/parameters.hpp"

using namespace densus;
using namespace densus::campaign;

namespace {

const std::string fuzz_file = "fuzz.toml";  // the name parse_campaign_text puts in messages

std::vector<std::string> campaign_texts() {
  std::vector<std::string> texts;
  for (const char* name : {"fig1.toml", "fig2_fig3.toml", "fig2_inset.toml"}) {
    std::ifstream in(std::filesystem::path(DENSUS_CAMPAIGN_DIR) / name);
    std::stringstream s;
    s << in.rdbuf();
    texts.push_back(s.str());
  }
  return texts;
}

// What a mutation may insert or substitute.
const std::vector<std::string> special_tokens = {
    "[", "]", "[[", "]]", "=", "\"", "'", "\"\"\"", "'''", "#", ",", ".", "{", "}", "\n", "\\",
    std::string(1, '\0'), "\t", "\r", "\r\n", " ", "-", "+", "_", "e", "0x", ":", "\xff",
    "\xc3\xa9", "\\u0000", "inf", "nan", "=\n", "[tiers.", "[[points]]\n", "\"\\n\""};
const std::vector<std::string> odd_values = {
    "1e308", "1.7976931348623157e308", "1e400", "-1e400", "9223372036854775807",
    "9223372036854775808", "-9223372036854775808", "18446744073709551616",
    "99999999999999999999999", "1e-320", "4.9e-324", "-4.9e-324", "2.2250738585072014e-308",
    "nan", "+nan", "-nan", "inf", "+inf", "-inf", "-1", "-1000000", "0", "-0", "0.0", "-0.0",
    "1_000_000_000", "0x7fffffffffffffff", "0o777", "0b101", "2147483647", "2147483648",
    "-2147483649", "4294967296", "1000000000", "100000", "3.5", "1e3", "\"7\"", "true", "false",
    "[]", "[1, 2]", "[[1]]", "[0.1, \"a\"]", "{}", "{ a = 1 }", "1979-05-27", "07:32:00",
    "1979-05-27T07:32:00Z", "\"\"", "''", "\"quick\"", "[\"quick\"]", "[\"paper\", \"quick\"]"};
const std::vector<std::string> odd_lines = {
    "foo = 1", "n_grain = 3", "mu = 0.4", "output = \"x.h5\"", "[unknown]", "[tiers.extra]",
    "[[points]]", "[[grids]]", "[defaults]", "[tiers]", "[points]", "[[tiers]]",
    "tiers = [\"quick\"]", "tiers = [\"nope\"]", "tiers = \"quick\"", "tiers = [1]", "tiers = []",
    "I_over_J = 0", "I_over_J = [0, 1, 10]", "inertial_number = 0.1",
    "inertial_number = [0.01, 0.1]", "K = 0.01", "phi_target = 0.78", "points = 3",
    "defaults = 1", "grids = [1]", "a.b.c = 1", "\"quoted key\" = 1", "\"a\\nb\" = 1",
    "defaults.mu_p = 0.1", "tiers.quick.n_grains = 9", "= 1", "x =", "[[grids]]\nI_over_J = []"};

/// One random mutation of `text`.
std::string mutate(std::string text, std::mt19937_64& rng) {
  auto pick = [&rng](std::size_t n) { return n ? static_cast<std::size_t>(rng() % n) : 0; };
  auto any_of = [&](const std::vector<std::string>& v) { return v[pick(v.size())]; };
  std::vector<std::size_t> starts = {0};  // line starts
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(i + 1);
  auto line = [&](std::size_t k) {
    const std::size_t a = starts[k], b = k + 1 < starts.size() ? starts[k + 1] : text.size();
    return std::pair{a, b - a};
  };
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"replicates", "phi_tolerance", "phi_max_runs", "K",
                                  "phi_target", "tiers"};
    for (const ParamInfo& p : param_table()) k.push_back(p.key);
    return k;
  }();
  switch (pick(12)) {
    case 0:  // flip one bit
      if (!text.empty()) text[pick(text.size())] ^= static_cast<char>(1 << pick(8));
      break;
    case 1:  // one byte replaced by any byte
      if (!text.empty()) text[pick(text.size())] = static_cast<char>(pick(256));
      break;
    case 2:  // delete a few bytes
      if (!text.empty()) text.erase(pick(text.size()), 1 + pick(16));
      break;
    case 3:  // insert a TOML-special token
      text.insert(pick(text.size() + 1), any_of(special_tokens));
      break;
    case 4: {  // duplicate a line (often a duplicate key or table)
      const auto [a, n] = line(pick(starts.size()));
      const std::string copy = text.substr(a, n);
      text.insert(line(pick(starts.size())).first, copy.ends_with('\n') ? copy : copy + "\n");
      break;
    }
    case 5: {  // remove a line
      const auto [a, n] = line(pick(starts.size()));
      text.erase(a, n);
      break;
    }
    case 6: {  // swap two lines
      const std::size_t i = pick(starts.size()), j = pick(starts.size());
      if (i == j) break;
      const auto [a, n] = line(std::min(i, j));
      const auto [b, m] = line(std::max(i, j));
      const std::string first = text.substr(a, n), second = text.substr(b, m);
      text.replace(b, m, first);
      text.replace(a, n, second);
      break;
    }
    case 7:
    case 8: {  // a value replaced by an odd one: huge, tiny, non-finite, negative, wrong type
      std::vector<std::size_t> values;
      for (std::size_t i = 0; i + 1 < text.size(); ++i)
        if (text[i] == '=' && text[i + 1] == ' ') values.push_back(i + 2);
      if (values.empty()) break;
      const std::size_t at = values[pick(values.size())];
      std::size_t end = at;
      while (end < text.size() && text[end] != '\n' && text[end] != '#') ++end;
      while (end > at && text[end - 1] == ' ') --end;
      text.replace(at, end - at, any_of(odd_values));
      break;
    }
    case 9:  // a line of a known key with an odd value, anywhere
      text.insert(line(pick(starts.size())).first,
                  any_of(keys) + " = " + any_of(odd_values) + "\n");
      break;
    case 10:  // an odd line: unknown keys and sections, misplaced control numbers
      text.insert(line(pick(starts.size())).first, any_of(odd_lines) + "\n");
      break;
    default:  // truncated
      text.resize(pick(text.size() + 1));
      break;
  }
  return text;
}

/// Problems with the message of a rejection (empty if it is clear): one problem per line,
/// each "fuzz.toml[:line]: ['key': ]what" with a non-empty what.
std::string unclear(const std::string& message) {
  if (message.empty()) return "empty message";
  std::istringstream lines(message);
  std::string l;
  while (std::getline(lines, l)) {
    if (l.rfind(fuzz_file, 0) != 0) return "line does not name the file: '" + l + "'";
    std::size_t at = fuzz_file.size();
    if (at < l.size() && l[at] == ':' && at + 1 < l.size() && std::isdigit(l[at + 1]))
      for (++at; at < l.size() && std::isdigit(l[at]);) ++at;
    if (l.compare(at, 2, ": ") != 0 || l.size() <= at + 2)
      return "line has no 'file[:line]: what' form: '" + l + "'";
  }
  return "";
}

enum class Outcome { accepted, rejected };

/// Parses and resolves `text` as the runner does (densus_campaign's load()); on acceptance,
/// checks that densus_run takes the arguments of its runs (first, middle, last) back unchanged.
/// Fails the test on any other exception or an unclear message.
Outcome parse_and_check(const std::string& text, const std::string& tier) {
  std::vector<Point> points;
  try {
    points = resolve_points({parse_campaign_text(text, fuzz_file, tier)});
  } catch (const InputError& e) {
    const std::string problem = unclear(e.what());
    EXPECT_EQ(problem, "") << "input:\n" << text;
    return Outcome::rejected;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": '" << e.what()
                  << "'; input:\n" << text;
    return Outcome::rejected;
  } catch (...) {
    ADD_FAILURE() << "not a std::exception; input:\n" << text;
    return Outcome::rejected;
  }
  if (points.empty()) {
    ADD_FAILURE() << "accepted without a run; input:\n" << text;
    return Outcome::accepted;
  }
  // The first, middle and last runs (all of them would make the paper tiers' 80 runs cost
  // most of the test's time; the mutations act on the defaults, tiers and grids they share).
  for (const std::size_t k : {std::size_t{0}, points.size() / 2, points.size() - 1}) {
    const Point& pt = points[k];
    const std::vector<std::string> args = engine_arguments("densus_run", pt.params, "");
    RunParams back;
    for (std::size_t a = 1; a < args.size(); ++a) {
      const std::size_t eq = args[a].find('=');
      try {
        set_param(back, args[a].substr(0, eq), args[a].substr(eq + 1));
      } catch (const std::exception& e) {
        ADD_FAILURE() << "densus_run refuses '" << args[a] << "': " << e.what() << "; input:\n"
                      << text;
      }
    }
    EXPECT_NO_THROW(validate(back)) << "input:\n" << text;
    for (const ParamInfo& info : param_table())
      EXPECT_EQ(get_param(back, info.key), get_param(pt.params, info.key)) << info.key;
  }
  return Outcome::accepted;
}

}  // namespace

TEST(ParserFuzz, TheRealCampaignFilesAreAccepted) {
  for (const std::string& text : campaign_texts()) {
    ASSERT_FALSE(text.empty()) << "campaign files not found in " << DENSUS_CAMPAIGN_DIR;
    for (const char* tier : {"quick", "paper"})
      EXPECT_EQ(parse_and_check(text, tier), Outcome::accepted) << tier;
  }
}

TEST(ParserFuzz, HundredThousandMutatedCampaignsAreAcceptedOrClearlyRejected) {
  const std::vector<std::string> texts = campaign_texts();
  std::mt19937_64 rng(20240909);
  constexpr int inputs = 100000;
  int accepted = 0;
  for (int i = 0; i < inputs; ++i) {
    std::string text = texts[rng() % texts.size()];
    const int mutations = 1 + static_cast<int>(rng() % 4);
    for (int m = 0; m < mutations; ++m) text = mutate(std::move(text), rng);
    accepted += parse_and_check(text, i % 2 ? "paper" : "quick") == Outcome::accepted;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "stopped at input " << i;
      return;
    }
  }
  // Both sides are exercised: neither every mutation breaks the file, nor none does.
  EXPECT_GT(accepted, inputs / 20);
  EXPECT_LT(accepted, inputs - inputs / 20);
  std::printf("%d of %d mutated campaigns accepted\n", accepted, inputs);
}

// Inputs that asked for enormous amounts of work or memory, or fell outside what the
// conversions take: each is rejected with a message that names the key, before anything is
// allocated.
TEST(ParserFuzz, HugeCountsAndTinyNumbersAreRejectedByName) {
  const std::string head =
      "[defaults]\nalpha = 1\n[tiers.quick]\n[[points]]\nI_over_J = 0\ninertial_number = 0.1\n";
  struct Case {
    std::string extra, key;
  };
  const std::vector<Case> cases = {
      {"replicates = 1000000000000\n", "'replicates'"},
      {"replicates = 4294967297\n", "'replicates'"},  // 2^32 + 1: not 1 after a cast to int
      {"replicates = -9223372036854775808\n", "'replicates'"},
      {"phi_max_runs = 4294967297\n", "'phi_max_runs'"},
      {"n_grains = 9223372036854775807\n", "'n_grains'"},
      {"profile_memory = 4294967297\n", "'profile_memory'"},
      {"n_slabs = 4294967296\n", "'n_slabs'"},
      {"profile_every = 4294967297\n", "'profile_every'"},
      {"mu_p = 1e-320\n", ""},  // tiny but a number: accepted
      {"phi_tolerance = 4.9e-324\n", ""},
      {"phi_target = 1e-320\n", ""},
  };
  for (const Case& c : cases) {
    std::string message;
    try {
      resolve_points({parse_campaign_text(head + c.extra, fuzz_file, "quick")});
    } catch (const InputError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.extra << ": not an InputError: " << e.what();
      continue;
    }
    if (c.key.empty()) {
      EXPECT_EQ(message, "") << c.extra;
    } else {
      EXPECT_NE(message.find(c.key), std::string::npos) << c.extra << " gives: " << message;
      EXPECT_EQ(unclear(message), "") << message;
    }
  }
  // A grid of 12^6 nodes, or replicates over a big grid: refused, not expanded.
  std::string axes;
  for (const char* key : {"mu_p", "restitution", "kn", "skin", "aspect", "wall_mass_factor"}) {
    axes += std::string(key) + " = [";
    for (int v = 1; v <= 12; ++v) axes += (v > 1 ? ", " : "") + std::to_string(0.05 * v);
    axes += "]\n";
  }
  const std::string grid = "[defaults]\n[tiers.quick]\n[[grids]]\nI_over_J = [0]\n"
                           "inertial_number = [0.1]\n" + axes;
  EXPECT_THROW(parse_campaign_text(grid, fuzz_file, "quick"), InputError);
  std::string small_grid = "[defaults]\nreplicates = 1000\n[tiers.quick]\n[[grids]]\n"
                           "I_over_J = [0]\ninertial_number = [0.1]\n";
  for (const char* key : {"mu_p", "restitution", "kn"}) {
    small_grid += std::string(key) + " = [";
    for (int v = 1; v <= 8; ++v) small_grid += (v > 1 ? ", " : "") + std::to_string(0.1 * v);
    small_grid += "]\n";
  }
  try {  // 512 nodes x 1000 replicates
    resolve_points({parse_campaign_text(small_grid, fuzz_file, "quick")});
    ADD_FAILURE() << "512000 runs accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(unclear(e.what()), "") << e.what();
  }
}

namespace {
/// A value for a key=value pair: an odd value, a mutated valid one, or random bytes.
std::string fuzz_value(std::mt19937_64& rng) {
  auto pick = [&rng](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  switch (pick(4)) {
    case 0:
      return odd_values[pick(odd_values.size())];
    case 1: {
      std::string v = get_param(RunParams{}, param_table()[pick(param_table().size())].key);
      if (!v.empty()) v[pick(v.size())] = "0123456789.e-+x_ n"[pick(18)];
      return v;
    }
    case 2: {
      std::string v = std::to_string(static_cast<std::int64_t>(rng()));
      return pick(2) ? v : v + "e" + std::to_string(static_cast<int>(pick(700)) - 350);
    }
    default: {
      std::string v(pick(12), ' ');
      for (char& c : v) c = static_cast<char>(pick(256));
      return v;
    }
  }
}
}  // namespace

TEST(ParameterFuzz, KeyValuePairsAreTakenOrRefusedByName) {
  std::mt19937_64 rng(99);
  const std::vector<ParamInfo>& table = param_table();
  constexpr int inputs = 100000;
  int taken = 0, valid = 0;
  RunParams p;
  for (int i = 0; i < inputs && !::testing::Test::HasFailure(); ++i) {
    std::string key = table[rng() % table.size()].key;
    if (rng() % 10 == 0)  // any byte but NUL: keys come from argv or the parameter table
      key[rng() % key.size()] = static_cast<char>(1 + rng() % 255);
    const std::string value = fuzz_value(rng);
    try {
      set_param(p, key, value);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos)
          << "key '" << key << "' value '" << value << "': " << e.what();
      continue;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "key '" << key << "' value '" << value << "': " << e.what();
      continue;
    }
    ++taken;
    // What the result file records reads back as the same value.
    RunParams q;
    set_param(q, key, get_param(p, key));
    EXPECT_EQ(get_param(q, key), get_param(p, key)) << key << " = " << value;
    try {
      validate(p);
      ++valid;
      // A run validate() lets through can be carried out: every real is finite.
      for (const ParamInfo& info : table)
        if (info.type == "real") {
          const double v = std::strtod(get_param(p, info.key).c_str(), nullptr);
          EXPECT_TRUE(std::isfinite(v)) << info.key << " = " << v << " passed validate()";
        }
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("parameter '", 0), 0u) << e.what();
      p = RunParams{};  // start again from the defaults, so later pairs can pass validate()
    }
  }
  EXPECT_GT(taken, inputs / 10);
  EXPECT_GT(valid, inputs / 100);
  std::printf("%d of %d pairs taken, %d left valid parameters\n", taken, inputs, valid);
}
