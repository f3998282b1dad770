// Campaign files: expansion of grids and draws, the derived scenarios the loader reads, the
// statistics of the report, and the Slurm array specification.
#include "campaign/campaign_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "campaign/campaign_report.hpp"
#include "campaign/campaign_slurm.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::campaign {
namespace {

using namespace scripting;  // the scenarios campaign files name

Campaign FromText(const std::string& body) {
  return LoadCampaignString("return {\n  scenario = \"koreasat_i2\", metrics = { \"result\" },\n" + body + "\n}\n",
                            "test_campaign.lua");
}

double Num(const ParamValue& v) { return std::get<double>(v); }

// What loading, expanding and validating the campaign says ("accepted" when nothing).
std::string RefusalOf(const std::string& body) {
  try {
    const Campaign c = FromText(body);
    ValidateCampaign(c, ExpandRuns(c));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CampaignFile, GridIsTheCartesianProductLastAxisFastest) {
  const Campaign c = FromText(R"(sweep = { ["orbit.i_deg"] = { 1, 2, 3 }, ["control.torquer.law"] = { "paper", "momentum" } },
                                 seed = 5)");
  const std::vector<RunSpec> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 6u);
  // Axes sorted by path: control.torquer.law (slowest), then orbit.i_deg.
  EXPECT_EQ(runs[0].params[0].first, "control.torquer.law");
  EXPECT_EQ(std::get<std::string>(runs[0].params[0].second), "paper");
  EXPECT_EQ(Num(runs[2].params[1].second), 3.0);
  EXPECT_EQ(std::get<std::string>(runs[3].params[0].second), "momentum");
  EXPECT_EQ(Num(runs[3].params[1].second), 1.0);
  std::set<std::pair<std::string, double>> seen;
  for (const RunSpec& r : runs) {
    seen.emplace(std::get<std::string>(r.params[0].second), Num(r.params[1].second));
    EXPECT_TRUE(r.has_seed);
    EXPECT_EQ(r.seed, 5u);
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(runs[5].id, "0005");
}

TEST(CampaignFile, DerivedScenarioCarriesEveryValueIntoTheLoadedScenario) {
  const Campaign c = FromText(R"(duration = "3h", sweep = { ["orbit.i_deg"] = { 3.5 }, ["control.torquer.threshold_deg"] = { 0.25 },
                                 ["control.torquer.law"] = { "paper" }, ["sensors.earth_sensor_noise_var_rad2"] = { 1.5e-7 } }, seed = 42)");
  const std::vector<RunSpec> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 1u);
  const sim::Scenario s = LoadScenarioString(DerivedScenarioSource(c, runs[0]), "runs/0000/scenario.lua");
  EXPECT_DOUBLE_EQ(s.orbit.elements.i_rad, 3.5 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(s.control.torquer.threshold_rad, 0.25 * std::numbers::pi / 180.0);
  EXPECT_EQ(s.control.torquer.law, sim::TorquerLaw::kPaper);
  EXPECT_DOUBLE_EQ(s.sensors.earth_sensor_noise_var_rad2, 1.5e-7);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.default_duration_s, 3 * 3600.0);
  // What is not swept is the base's: KOREASAT's wheel.
  const sim::Scenario base = LoadScenarioFile(DefaultScenarioPath());
  EXPECT_EQ(s.spacecraft.h_nominal_Nms, base.spacecraft.h_nominal_Nms);
  EXPECT_NO_THROW(ValidateCampaign(c, runs));
}

TEST(CampaignFile, NormalDrawsHaveTheirMeanAndSigma) {
  const Campaign c = FromText(R"(monte_carlo = { runs = 4000, seed0 = 11, vary = {
      ["initial.roll_deg"] = normal(0.5, 0.2), ["initial.yaw_deg"] = uniform(-1, 3),
      ["control.torquer.law"] = choice{ "paper", "momentum" } } })");
  const std::vector<RunSpec> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 4000u);
  double sum = 0, sum2 = 0, usum = 0, umin = 1e9, umax = -1e9;
  int paper = 0;
  for (const RunSpec& r : runs) {
    ASSERT_EQ(r.params.size(), 3u);  // sorted: control.torquer.law, initial.roll_deg, initial.yaw_deg
    if (std::get<std::string>(r.params[0].second) == "paper") ++paper;
    const double x = Num(r.params[1].second), u = Num(r.params[2].second);
    sum += x;
    sum2 += x * x;
    usum += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    EXPECT_EQ(r.seed, 11u + static_cast<std::uint64_t>(r.index));
  }
  const double n = 4000, mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Standard errors: σ/√n = 0.0032 for the mean, σ/√(2n) = 0.0022 for σ; 4 of them.
  EXPECT_NEAR(mean, 0.5, 4 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.2, 4 * 0.2 / std::sqrt(2 * n));
  // uniform(-1, 3): mean 1, σ = 4/√12.
  EXPECT_NEAR(usum / n, 1.0, 4 * (4 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_GE(umin, -1.0);
  EXPECT_LT(umax, 3.0);
  EXPECT_NEAR(paper / n, 0.5, 4 * 0.5 / std::sqrt(n));
  // The same file draws the same values.
  const std::vector<RunSpec> again = ExpandRuns(c);
  EXPECT_EQ(Num(again[1234].params[1].second), Num(runs[1234].params[1].second));
}

TEST(CampaignFile, RefusesBadEntriesNamingThem) {
  EXPECT_NE(RefusalOf(R"(sweep = { ["control.torquer.treshold_deg"] = { 0.1 } })").find(
                "sweep[\"control.torquer.treshold_deg\"]: scenario runs/check/scenario.lua: unknown field "
                "control.torquer.treshold_deg; did you mean threshold_deg?"),
            std::string::npos);
  EXPECT_NE(RefusalOf(R"(monte_carlo = { runs = 2, vary = { ["initial.roll_deg"] = normal(0, -1) } })")
                .find("monte_carlo.vary[\"initial.roll_deg\"] normal(mu, sigma): sigma must be >= 0, got -1"),
            std::string::npos);
  EXPECT_NE(RefusalOf("sweep = {}").find("sweep must name at least one field"), std::string::npos);
  EXPECT_NE(RefusalOf(R"(sweep = { ["orbit.i_deg"] = { 1, -2 } })").find("run 0001 (orbit.i_deg = -2)"), std::string::npos);
  EXPECT_NE(RefusalOf(R"(monte_carlo = { runs = 2, vary = { ["orbit.i_deg"] = 3 } })")
                .find("monte_carlo.vary[\"orbit.i_deg\"] must be normal(mu, sigma), uniform(a, b) or choice{...}"),
            std::string::npos);
  EXPECT_NE(RefusalOf(R"(sweep = { ["orbit.i_deg"] = { 1 } }, metrics = {})").find("metrics must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(RefusalOf("sweep = { [\"orbit.i_deg\"] = { 1 } }, x = os.exit()").find("undefined global 'os'"), std::string::npos);
}

TEST(CampaignFile, CasesAreRunsInTheirOrderWithTheUnionOfTheirPaths) {
  const Campaign c = FromText(R"(cases = {
      { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 1200 },
      { ["control.pivot.mode"] = "continuous", ["control.pivot.update_s"] = 120 } }, seed = 3)");
  const std::vector<RunSpec> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(ParameterPaths(c), (std::vector<std::string>{"control.pivot.interval_s", "control.pivot.mode",
                                                          "control.pivot.update_s"}));
  ASSERT_EQ(runs[1].params.size(), 2u);
  EXPECT_EQ(runs[1].params[0].first, "control.pivot.mode");  // sorted by path within a case
  EXPECT_TRUE(runs[1].has_seed);
  ValidateCampaign(c, runs);
  // The case's values reach the loaded scenario; what a case leaves out keeps the base's.
  const sim::Scenario s0 = LoadScenarioString(DerivedScenarioSource(c, runs[0]), "runs/0000/scenario.lua");
  const sim::Scenario s1 = LoadScenarioString(DerivedScenarioSource(c, runs[1]), "runs/0001/scenario.lua");
  EXPECT_EQ(s0.control.pivot.mode, sim::PivotMode::kPairs);
  EXPECT_DOUBLE_EQ(s0.control.pivot.interval_s, 1200.0);
  EXPECT_EQ(s1.control.pivot.mode, sim::PivotMode::kContinuous);
  EXPECT_DOUBLE_EQ(s1.control.pivot.update_s, 120.0);
  EXPECT_DOUBLE_EQ(s1.control.pivot.interval_s, 1800.0);
  EXPECT_EQ(s1.seed, 3u);
}

TEST(CampaignFile, RefusesBadCasesNamingThem) {
  EXPECT_NE(RefusalOf("cases = {}").find("cases must be a non-empty list of tables"), std::string::npos);
  EXPECT_NE(RefusalOf(R"(cases = { { ["orbit.i_deg"] = 1 }, {} })").find("cases[2] must be a non-empty table"),
            std::string::npos);
  EXPECT_NE(RefusalOf(R"(cases = { { ["control.pivot.mode"] = "continous" } })")
                .find("cases[1] (control.pivot.mode = \"continous\"): scenario runs/check/scenario.lua: "
                      "control.pivot.mode must be one of \"pairs\", \"continuous\""),
            std::string::npos);
  // Values valid together are not judged one at a time (600 s allows a 300 s lead, 1800 s's default 900 not).
  EXPECT_EQ(RefusalOf(R"(cases = { { ["control.pivot.interval_s"] = 600, ["control.pivot.lead_s"] = 300 } })"),
            "accepted");
  EXPECT_NE(RefusalOf(R"(cases = { { ["orbit.i_deg"] = 1 } }, sweep = { ["orbit.i_deg"] = { 1 } })")
                .find("needs exactly one of sweep = {...}, cases = {...} or monte_carlo = {...}"),
            std::string::npos);
}

TEST(CampaignReport, PercentilesInterpolateOrderStatistics) {
  const std::vector<double> v{1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.95), 4.0 + 0.8 * 6.0);  // h = 0.95·4 = 3.8
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 10.0);
  const Stats s = ComputeStats({10, 4, 3, 2, 1});
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt((9 + 4 + 1 + 0 + 36) / 4.0));
  EXPECT_EQ(ComputeStats({}).n, 0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(CampaignReport, JsonPathsReachNestedFields) {
  const nlohmann::json j = nlohmann::json::parse(R"({"tracking": {"yaw": {"max_deg": 0.3}}, "result": "pass"})");
  EXPECT_EQ(JsonAtPath(j, "tracking.yaw.max_deg")->get<double>(), 0.3);
  EXPECT_EQ(JsonAtPath(j, "result")->get<std::string>(), "pass");
  EXPECT_FALSE(JsonAtPath(j, "tracking.roll.max_deg").has_value());
  EXPECT_FALSE(JsonAtPath(j, "result.x").has_value());
}

TEST(CampaignSlurm, ArraySpecCompressesRuns) {
  EXPECT_EQ(ArraySpec({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(ArraySpec({3, 11, 19}), "3,11,19");
  EXPECT_EQ(ArraySpec({0, 1, 5, 7, 8, 9}), "0-1,5,7-9");
  EXPECT_EQ(ArraySpec({}), "");
}

}  // namespace
}  // namespace tiltops::campaign
