// Campaign files: the format, the control numbers, and every kind of bad input (each names the
// file, the line and the key); the run identity; the phi search against a model phi(I).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "campaigns/runner/identity.hpp"
#include "campaigns/runner/parse.hpp"
#include "campaigns/runner/phi_search.hpp"
#include "campaigns/runner/point.hpp"

using namespace densus;
using namespace densus::campaign;

namespace {

std::vector<Point> resolve(const std::string& text, const std::string& tier = "quick") {
  return resolve_points({parse_campaign_text(text, "test.toml", tier)});
}

/// The InputError message of `text`, or "" if it is fine.
std::string error_of(const std::string& text, const std::string& tier = "quick") {
  try {
    resolve(text, tier);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string head =
    "[defaults]\nalpha = 0.7\n[tiers.quick]\nn_grains = 200\n[tiers.paper]\n";

}  // namespace

TEST(CampaignFormat, DefaultsTierAndPointOverridesInThatOrder) {
  const auto points = resolve(head +
                              "mu_p = 0.1\n"  // paper tier only
                              "[[points]]\nI_over_J = 10\ninertial_number = 0.1\n"
                              "[[points]]\nI_over_J = 10\ninertial_number = 0.1\nn_grains = 150\n");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].params.n_grains, 200);                  // tier over engine default
  EXPECT_EQ(points[1].params.n_grains, 150);                   // point over tier
  EXPECT_DOUBLE_EQ(points[0].params.mu_p, RunParams{}.mu_p);  // other tier not applied
  EXPECT_DOUBLE_EQ(points[0].params.alpha, 0.7);
}

TEST(CampaignFormat, GridsAreProductsAndTiersSelectEntries) {
  const std::string text =
      head +
      "[[grids]]\nI_over_J = [1, 10, 100]\ninertial_number = [0.01, 0.1]\n"
      "[[grids]]\ntiers = [\"paper\"]\nI_over_J = [1]\ninertial_number = [1e-3]\n";
  EXPECT_EQ(resolve(text, "quick").size(), 6u);
  EXPECT_EQ(resolve(text, "paper").size(), 7u);
  const auto points = resolve(text, "quick");
  EXPECT_DOUBLE_EQ(points[1].params.I_over_J, 1.0);  // first axis varies slowest
  EXPECT_DOUBLE_EQ(points[1].params.inertial_number, 0.1);
  EXPECT_NE(points[1].label.find("I_over_J=1, inertial_number=0.1"), std::string::npos);
}

TEST(CampaignFormat, ReplicatesTakeSuccessiveSeeds) {
  const auto points =
      resolve(head + "[[points]]\nI_over_J = 0\ninertial_number = 0.1\nseed = 7\nreplicates = 3\n");
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].params.seed, 7);
  EXPECT_EQ(points[2].params.seed, 9);
  // The last seed must exist: 2^63 - 1 takes one replicate, not two.
  const std::string top = "seed = 9223372036854775807\n";
  EXPECT_EQ(resolve(head + "[[points]]\nI_over_J = 0\ninertial_number = 0.1\n" + top).size(), 1u);
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 0\ninertial_number = 0.1\n" + top +
                     "replicates = 2\n")
                .find("'replicates': seed + replicates - 1 exceeds"),
            std::string::npos);
}

TEST(ControlNumbers, KGivesTheInertialNumber) {
  for (double r : {0.0, 0.1, 1.0, 1e4}) {
    const double I = inertial_from_K(0.0068, r, 0.7);
    EXPECT_NEAR(K_of(I, r, 0.7), 0.0068, 1e-12) << "I/J = " << r;
  }
  EXPECT_NEAR(inertial_from_K(0.0068, 0.0, 0.7), std::sqrt(0.0068 / 0.7), 1e-15);
  EXPECT_NEAR(inertial_from_K(1e-3, 0.5, 0.0), 5e-4, 1e-15);  // alpha = 0: I = K I/J
  const auto points = resolve(head + "[[points]]\nI_over_J = 10\nK = 0.0068\n");
  EXPECT_NEAR(K_of(points[0].params.inertial_number, 10, 0.7), 0.0068, 1e-12);
}

TEST(ControlNumbers, PhiTargetStartsFromItsKOrI) {
  const auto points = resolve(head +
                              "[[points]]\nI_over_J = 10\nphi_target = 0.78\nK = 0.0068\n"
                              "[[points]]\nI_over_J = 1\nphi_target = 0.78\n");
  EXPECT_EQ(points[0].control, Control::phi_target);
  EXPECT_NEAR(points[0].params.inertial_number, inertial_from_K(0.0068, 10, 0.7), 1e-15);
  EXPECT_DOUBLE_EQ(points[1].params.inertial_number, 0.01);
}

// --- bad input: each message names file:line and the key ---

TEST(BadInput, UnknownKeySuggestsTheNearest) {
  const std::string e =
      error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\nn_grain = 9\n");
  EXPECT_NE(e.find("test.toml:9: 'n_grain': unknown key (did you mean 'n_grains'?)"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of("[defaults]\nmu = 0.4\n[tiers.quick]\n").find("did you mean 'mu_p'"),
            std::string::npos);
  EXPECT_NE(error_of("[default]\n[tiers.quick]\n").find("did you mean 'defaults'"),
            std::string::npos);
}

TEST(BadInput, WrongTypes) {
  const std::string p = "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n";
  EXPECT_NE(error_of(head + p + "n_grains = \"many\"\n")
                .find(":9: 'n_grains': expects an integer, got a string"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + p + "n_grains = 250.5\n").find("'n_grains': expects an integer, got a real"),
      std::string::npos);
  EXPECT_NE(error_of(head + p + "mu_p = \"0.4\"\n").find("'mu_p': expects a number, got a string"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + p + "mu_p = [0.1, 0.2]\n").find("'mu_p': arrays (axes) belong in [[grids]]"),
      std::string::npos);
  EXPECT_NE(error_of(head + p + "start_from = 3\n").find("'start_from': expects a string"),
            std::string::npos);
}

TEST(BadInput, OutOfRangeValues) {
  auto point = [](const std::string& body) { return error_of(head + "[[points]]\n" + body); };
  const std::string viscosity = point("I_over_J = -1\ninertial_number = 0.1\n");
  EXPECT_NE(viscosity.find("test.toml:7: 'I_over_J': must be >= 0"), std::string::npos)
      << viscosity;
  EXPECT_NE(point("I_over_J = 1\ninertial_number = 0\n")
                .find(":8: 'inertial_number': must lie in (0, 10)"),
            std::string::npos);
  EXPECT_NE(point("I_over_J = 1\ninertial_number = -0.1\n").find("'inertial_number'"),
            std::string::npos);
  EXPECT_NE(point("I_over_J = 1\nphi_target = 1.2\n").find(":8: 'phi_target': must lie in (0, 1)"),
            std::string::npos);
  EXPECT_NE(point("I_over_J = 1\nphi_target = 0\n").find("'phi_target': must lie in (0, 1)"),
            std::string::npos);
  EXPECT_NE(point("I_over_J = 1\nK = -1\n").find(":8: 'K': must be > 0"), std::string::npos);
  EXPECT_NE(point("I_over_J = 1\nphi_target = 0.78\nphi_slope = 0.02\n")
                .find(":9: 'phi_slope': must lie in (-1, 0)"),
            std::string::npos);
  EXPECT_NE(point("I_over_J = 1\nK = 100\n").find("'K': gives I ="), std::string::npos);
  EXPECT_NE(
      point("I_over_J = 1\ninertial_number = 0.1\nn_grains = 8\n").find(":9: 'n_grains': must be"),
      std::string::npos);
  EXPECT_NE(point("I_over_J = 1\ninertial_number = 0.1\nreplicates = 0\n")
                .find("'replicates': must be >= 1"),
            std::string::npos);
  // in the tier table: the line of the tier's value
  EXPECT_NE(
      error_of("[tiers.quick]\nn_grains = 3\n[[points]]\nI_over_J = 1\ninertial_number = 0.1\n")
          .find("test.toml:2: 'n_grains'"),
      std::string::npos);
}

TEST(BadInput, ControlNumbers) {
  EXPECT_NE(error_of(head + "[[points]]\ninertial_number = 0.1\n").find("needs I_over_J"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 1\n").find(":6: a point needs exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\nK = 0.01\n")
                .find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of("[tiers.quick]\n[[points]]\nI_over_J = 1\nK = 0.01\n")
                .find("test.toml:4: 'K': needs alpha"),
            std::string::npos);
  EXPECT_NE(error_of("[defaults]\nK = 0.01\n[tiers.quick]\n[[points]]\nI_over_J = 1\n")
                .find("test.toml:2: 'K': is a control number"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\noutput = \"x.h5\"\n")
                .find("'output': is chosen by the runner"),
            std::string::npos);
}

TEST(BadInput, Continuation) {
  EXPECT_NE(error_of(head + "[[grids]]\nI_over_J = [1]\ninertial_number = [0.1, 0.2]\n"
                            "continuation = \"lower_I\"\n")
                .find("test.toml:9: 'continuation': must be \"higher_I\" or \"fresh\""),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n"
                            "continuation = \"higher_I\"\n")
                .find("'continuation': only a [[grids]] entry"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[grids]]\nI_over_J = [1]\nphi_target = [0.7, 0.75]\n"
                            "continuation = \"higher_I\"\n")
                .find("'continuation': a phi_target search already continues"),
            std::string::npos);
  EXPECT_NE(error_of("[defaults]\ncontinuation = \"higher_I\"\n[tiers.quick]\n[[grids]]\n"
                     "I_over_J = [1]\ninertial_number = [0.1]\n")
                .find("test.toml:2: 'continuation': is a setting of a point"),
            std::string::npos);
  const auto pts = resolve(head + "[[grids]]\nI_over_J = [1]\ninertial_number = [0.1, 0.2]\n"
                                  "continuation = \"higher_I\"\n");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_TRUE(pts[0].continues_from_higher_I && pts[1].continues_from_higher_I);
}

TEST(BadInput, DuplicatePoints) {
  const std::string e = error_of(head +
                                 "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n"
                                 "[[grids]]\nI_over_J = [1, 2]\ninertial_number = 0.1\n");
  EXPECT_NE(e.find("test.toml:9: duplicate point: [[grids]] #1 (I_over_J=1) (seed 1) is the same "
                   "as [[points]] #1 at test.toml:6"),
            std::string::npos)
      << e;
  // replicates are not duplicates; a different seed is not either
  EXPECT_EQ(error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\nreplicates = 2\n"
                            "[[points]]\nI_over_J = 1\ninertial_number = 0.1\nseed = 3\n"),
            "");
}

TEST(BadInput, AContinuedPointIsNotTheFreshOneButTheTopOfItsSequenceIs) {
  // A point continued from a higher I is another run than the fresh one (speed against error
  // compares the two); the highest I of a sequence starts fresh: the same run.
  const std::string fresh = "[[grids]]\nI_over_J = [1]\ninertial_number = [0.01, 0.02]\n";
  const std::string chain =
      "[[grids]]\nI_over_J = [1]\ninertial_number = [0.01, 0.02, 0.04]\n"
      "continuation = \"higher_I\"\n";
  EXPECT_EQ(error_of(head + chain + fresh), "");
  const std::string e =
      error_of(head + chain + "[[points]]\nI_over_J = 1\ninertial_number = 0.04\n");
  EXPECT_NE(e.find("duplicate point: [[grids]] #1 (I_over_J=1, inertial_number=0.04) (seed 1) "
                   "is the same as [[points]] #1"),
            std::string::npos)
      << e;
  // Two sequences that continue alike are the same runs.
  EXPECT_NE(error_of(head + chain + chain).find("duplicate point"), std::string::npos);
}

TEST(BadInput, TiersAndSections) {
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n", "full")
                .find("no tier 'full' (tiers here: paper, quick)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[points]]\ntiers = [\"quik\"]\nI_over_J = 1\ninertial_number = 0.1\n")
                .find(":7: 'tiers': no tier 'quik' in [tiers] (did you mean 'quick'?)"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + "[[points]]\ntiers = [\"paper\"]\nI_over_J = 1\ninertial_number = 0.1\n")
          .find("tier 'quick' has no points"),
      std::string::npos);
}

TEST(BadInput, SyntaxAndMissingFile) {
  EXPECT_NE(error_of(head + "[[points]]\nI_over_J = = 1\n").find("test.toml:7: TOML syntax"),
            std::string::npos);
  try {
    parse_campaign("/nonexistent/fig9.toml", "quick");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/fig9.toml: no such campaign file");
  }
}

TEST(BadInput, EveryProblemIsReported) {
  const std::string e = error_of(head +
                                 "[[points]]\nI_over_J = 1\ninertial_number = 0.1\n"
                                 "n_grain = 9\nmu_q = 1\n");
  EXPECT_NE(e.find("'n_grain'"), std::string::npos);
  EXPECT_NE(e.find("'mu_q'"), std::string::npos);
}

TEST(Identity, ChangesWithWhatChangesTheRunOnly) {
  RunParams a;
  const std::set<std::string> keys = {"n_grains", "mu_p"};
  const std::string id = hash_id(identity_text(a, keys));
  EXPECT_EQ(id.size(), 16u);
  RunParams b = a;
  b.checkpoint_seconds = 5;
  b.output = "elsewhere/x.h5";
  EXPECT_EQ(hash_id(identity_text(b, keys)), id);
  b.mu_p = 0.1;
  EXPECT_NE(hash_id(identity_text(b, keys)), id);
  RunParams c = a;
  c.seed = 2;  // always part of it, even when not set explicitly
  EXPECT_NE(hash_id(identity_text(c, {})), hash_id(identity_text(a, {})));
  RunParams d = a, e = a;
  d.start_from = "results/x/quick/abc.state.h5";
  e.start_from = "/elsewhere/abc.state.h5";
  EXPECT_EQ(identity_text(d, {"start_from"}), identity_text(e, {"start_from"}));
}

// --- the phi search on a model: phi = phi_c - b sqrt(K), the paper's fit ---

namespace {
double model_phi(double I, double I_over_J) {
  return 0.80 - 0.35 * std::sqrt(K_of(I, I_over_J, 0.7));
}
}  // namespace

TEST(PhiSearch, ConvergesOnThePapersFit) {
  for (double r : {0.1, 1.0, 10.0, 1000.0}) {
    PhiSearch s(0.78, 0.002, 8, inertial_from_K(0.02, r, 0.7));  // start off target
    while (auto I = s.next()) s.record(*I, model_phi(*I, r));
    EXPECT_TRUE(s.converged()) << "I/J = " << r;
    EXPECT_LE(s.iterates().size(), 5u) << "I/J = " << r;
    EXPECT_NEAR(s.iterates().back().phi, 0.78, 0.002);
  }
}

TEST(PhiSearch, ToleratesNoiseAndAWrongSlope) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  PhiSearch s(0.78, 0.006, 10, 0.3);
  while (auto I = s.next()) s.record(*I, model_phi(*I, 10.0) + noise(rng));
  EXPECT_TRUE(s.converged());
  // two measurements with phi rising in I (noise): falls back to the assumed slope
  PhiSearch t(0.78, 0.001, 5, 0.01);
  t.record(0.01, 0.770);
  t.record(0.02, 0.775);
  const double next = *t.next();
  EXPECT_LT(next, 0.02);  // phi too low: I must go down
  EXPECT_NEAR(std::log(0.02 / next), 0.005 / 0.02, 1e-9);
}

TEST(PhiSearch, AGivenFirstSlopeSavesARunWhereTheDefaultOvershoots) {
  // A steep branch, dphi/d ln I ~ -0.04 near the target (as Fig. 1's inertial end measures):
  // the default -0.02 steps twice too far, the campaign's phi_slope = -0.04 lands at once.
  auto steep = [](double I) { return 0.83 - 0.4 * I; };  // dphi/d ln I = -0.4 I = -0.04 at 0.1
  PhiSearch by_default(0.78, 0.002, 8, 0.09), given(0.78, 0.002, 8, 0.09, -0.04);
  for (PhiSearch* s : {&by_default, &given})
    while (auto I = s->next()) s->record(*I, steep(*I));
  EXPECT_TRUE(by_default.converged());
  EXPECT_TRUE(given.converged());
  EXPECT_EQ(given.iterates().size(), 2u);
  EXPECT_GT(by_default.iterates().size(), given.iterates().size());
  // the fallback, when noise makes the measured slope non-negative, is the given slope too
  PhiSearch t(0.78, 0.001, 5, 0.01, -0.04);
  t.record(0.01, 0.770);
  t.record(0.02, 0.775);
  EXPECT_NEAR(std::log(0.02 / *t.next()), 0.005 / 0.04, 1e-9);
}

TEST(PhiSearch, StopsAfterMaxRunsAndAtTheBounds) {
  PhiSearch s(0.5, 0.001, 3, 0.1);  // unreachable: the model stays above 0.7
  while (auto I = s.next()) s.record(*I, model_phi(*I, 10.0));
  EXPECT_FALSE(s.converged());
  EXPECT_EQ(s.iterates().size(), 3u);
  EXPECT_LE(s.iterates()[1].inertial_number / s.iterates()[0].inertial_number, 10.0 + 1e-9);
  PhiSearch t(0.99, 0.001, 50, 0.01);  // wants ever smaller I: pinned at I_min, gives up
  while (auto I = t.next()) t.record(*I, model_phi(*I, 10.0));
  EXPECT_FALSE(t.converged());
  EXPECT_DOUBLE_EQ(t.iterates().back().inertial_number, PhiSearch::I_min);
  EXPECT_LT(t.iterates().size(), 50u);
}
