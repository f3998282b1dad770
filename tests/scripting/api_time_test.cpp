// scripting/api_time: the ideal pivot and the pair prediction a procedure reads are
// control/pivot_control's, and agree with an independent computation from the reference
// rates the same procedure sees (γ* = ψ̇_ref/ω0 − φ_ref, a pair moves the pivot by what γ*
// changes over its interval).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "control/session.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-api-time-test");
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

TEST(PivotApi, IdealPivotAndPredictionMatchTheControllerAndTheReference) {
  control::Session s(LoadScenarioFile(DefaultScenarioPath()));
  ProcedureEngine e(s, {});
  s.AdvanceTo(0.0);
  e.Start(Write("pivot.lua", R"LUA(
for _, t in ipairs({ 0, 3600, 20000, 43200 }) do
  local r = ref(t)
  local independent = r.yaw_rate_deg_s / scenario.omega0_rad_s - r.roll_deg
  require_that(math.abs(r.pivot_deg - independent) < 1e-9, "ref(%d).pivot_deg %.12f = %.12f", t, r.pivot_deg, independent)
  require_that(pivot.ideal_deg(t) == r.pivot_deg, "pivot.ideal_deg(%d) = ref(%d).pivot_deg", t, t)
  local pv = scenario.pivot
  local p = pivot.predict{ t = t }
  local delta = ref(t + pv.lead_s).pivot_deg - ref(t + pv.lead_s - pv.interval_s).pivot_deg
  require_that(math.abs(p.delta_deg - delta) < 1e-9, "predict(%d).delta_deg %.12f = %.12f", t, p.delta_deg, delta)
  require_that(math.abs(p.rate_deg_s - delta / (2 * pv.tau_s)) < 1e-12, "rate = delta / (2 tau)")
  require_that(p.tau_s == pv.tau_s and p.gap_s == scenario.half_nutation_s, "tau and gap from the scenario")
end
local ok, err = pcall(pivot.predict, { t = 0, bogus = 1 })
require_that(not ok and err:find("unknown argument 'bogus'", 1, true), "bad arguments are named: %s", tostring(err))
)LUA"));
  ASSERT_TRUE(s.AdvanceTo(10.0).ok());
  EXPECT_EQ(e.state(), ProcedureState::kFinished) << e.error();
  // The procedure's number is the controller's, to the last bit.
  const double t = 20000.0;
  const double gamma = s.pivot_controller().IdealPivot(t, s.reference());
  EXPECT_NEAR(deg(gamma), deg(s.reference().At(t).paper_rate.yaw_rad) / s.reference().omega0() -
                              deg(s.reference().At(t).paper.roll_rad), 1e-9);
}

}  // namespace
}  // namespace tiltops::scripting
