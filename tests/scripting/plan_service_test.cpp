// The daily plan's service check (procedures/lib/plan.lua, check_service; issue 14): once
// settled it checks the EIRP loss and the polarization error the operator sees against
// tolerances.eirp_loss_max_dB and pol_error_max_deg, and writes the day's maxima and the
// tolerances to plan_dayN.csv. The maxima are the run's own: the same numbers as
// summary.json's "service" (day 3 of the default scenario is its settled window), and a
// tolerance tighter than what the day delivers fails the check.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "control/session.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-plan-service") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// plan_dayN.csv: t_s,utc,item,value,unit -> item -> value (the last row of each item).
std::map<std::string, double> PlanItems(const fs::path& file) {
  std::map<std::string, double> out;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,utc,item,value,unit");
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string t, utc, item, value;
    std::getline(ss, t, ',');
    std::getline(ss, utc, ',');
    std::getline(ss, item, ',');
    std::getline(ss, value, ',');
    if (!value.empty() && value.front() != '"') out[item] = std::stod(value);
  }
  return out;
}

RunOutcome RunPlan(const fs::path& out, const std::string& scenario_source = {}) {
  RunOptions o;
  o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/daily_plan.lua";
  o.duration_s = 3 * 86400.0;
  o.out_dir = out.string();
  if (!scenario_source.empty()) {
    o.scenario_source = scenario_source;
    o.scenario_name = "tight_service";
  }
  std::ostringstream log;
  return RunHeadless(o, log);
}

TEST(PlanService, Day3ReportsTheSettledServiceMaximaAndTheTolerances) {
  const fs::path out = TempDir("default");
  const RunOutcome r = RunPlan(out);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(r.checks_failed, 0);
  const std::map<std::string, double> day3 = PlanItems(out / "plan_day3.csv");
  for (const char* item : {"beam_error_max", "eirp_loss_max", "eirp_loss_tolerance", "pol_error_max", "pol_error_tolerance"}) {
    EXPECT_TRUE(day3.count(item)) << item;
  }
  const sim::Scenario sc = LoadScenarioFile(DefaultScenarioPath());
  EXPECT_DOUBLE_EQ(day3.at("eirp_loss_tolerance"), sc.tolerances.eirp_loss_max_dB);
  EXPECT_NEAR(day3.at("pol_error_tolerance"), deg(sc.tolerances.pol_error_max_rad), 1e-9);
  // The same maxima as summary.json's settled window (from settle_s = 2 d: day 3).
  std::ifstream js(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  const nlohmann::json& est = summary.at("service").at("estimate");
  ASSERT_DOUBLE_EQ(summary.at("service").at("window_start_s").get<double>(), sc.tolerances.settle_s);
  EXPECT_NEAR(day3.at("eirp_loss_max"), est.at("eirp_loss_dB").at("max_abs").get<double>(), 5e-5);
  EXPECT_NEAR(day3.at("pol_error_max"), est.at("pol_error_deg").at("max_abs").get<double>(), 5e-5);
  EXPECT_NEAR(day3.at("beam_error_max"), est.at("beam_error_km").at("max_abs").get<double>(), 5e-3);
  EXPECT_LE(day3.at("eirp_loss_max"), day3.at("eirp_loss_tolerance"));
  EXPECT_LE(day3.at("pol_error_max"), day3.at("pol_error_tolerance"));
  EXPECT_GT(day3.at("pol_error_max"), 0.0);
  // Days before settling are not checked for service: no service rows there.
  EXPECT_FALSE(PlanItems(out / "plan_day1.csv").count("eirp_loss_max"));
}

TEST(PlanService, AToleranceTighterThanTheDayFailsTheCheck) {
  const fs::path out = TempDir("tight");
  const RunOutcome r =
      RunPlan(out, "return { extends = 'koreasat_i2', tolerances = { pol_error_max_deg = 0.05 } }");
  EXPECT_EQ(r.exit_code, 1) << r.message;  // a failed check
  EXPECT_GE(r.checks_failed, 1);
  const std::map<std::string, double> day3 = PlanItems(out / "plan_day3.csv");
  EXPECT_DOUBLE_EQ(day3.at("pol_error_tolerance"), 0.05);
  EXPECT_GT(day3.at("pol_error_max"), 0.05);
  std::ifstream ev(out / "events.csv");
  std::stringstream all;
  all << ev.rdbuf();
  EXPECT_NE(all.str().find("polarization error max"), std::string::npos);
}

}  // namespace
}  // namespace tiltops::scripting
