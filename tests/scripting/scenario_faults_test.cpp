// The scenario's `faults` list (scripting/scenario_schema_faults.cpp): every kind read with
// its parameters in SI; a bad entry refused with its index and field named.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {
namespace {

sim::Scenario Load(const std::string& faults) {
  return LoadScenarioString("return { extends = 'koreasat_i2', faults = " + faults + " }", "f.lua");
}

std::string ErrorOf(const std::string& faults) {
  try {
    Load(faults);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument for " << faults;
  return "";
}

TEST(ScenarioFaults, EveryKindWithItsParameters) {
  const sim::Scenario s = Load(R"({
    { at = "6h", kind = "pivot_stuck", duration = "2h" },
    { at = "1d", kind = "earth_sensor_bias", axis = "pitch", value_deg = -0.1 },
    { at = 90, kind = "earth_sensor_noise", factor = 3 },
    { at = "1h", kind = "earth_sensor_dropout", duration = 600 },
    { at = "0", kind = "sensor_intrusion", body = "moon" },
    { at = "1d06:00:00", kind = "sensor_intrusion", body = "sun", value_deg = 0.5 },
    { at = "2h", kind = "telemetry_gap", duration = "10m" },
    { at = "2h", kind = "uplink_loss" },
    { at = "2h", kind = "uplink_delay", delay_s = 30 },
    { at = "2h", kind = "wheel_torque_degradation", factor = 0.5 },
    { at = "2h", kind = "pivot_drift", rate_deg_s = 0.001 },
    { at = "2h", kind = "torquer_stuck_on" },
    { at = "2h", kind = "torquer_failed_off" },
    { at = "2h", kind = "torquer_reversed" },
    { at = "2h", kind = "geomagnetic_disturbance", factor = -2 },
  })");
  ASSERT_EQ(s.faults.size(), 15u);
  EXPECT_EQ(s.faults[0].kind, sim::FaultKind::kPivotStuck);
  EXPECT_EQ(s.faults[0].at_s, 6 * 3600.0);
  EXPECT_EQ(s.faults[0].duration_s, 2 * 3600.0);
  EXPECT_EQ(s.faults[1].axis, sim::FaultAxis::kPitch);
  EXPECT_DOUBLE_EQ(s.faults[1].value, rad(-0.1));
  EXPECT_TRUE(s.faults[1].open_ended());
  EXPECT_EQ(s.faults[2].at_s, 90.0);
  EXPECT_EQ(s.faults[2].value, 3.0);
  EXPECT_EQ(s.faults[3].duration_s, 600.0);
  EXPECT_EQ(s.faults[4].body, sim::FaultBody::kMoon);
  EXPECT_DOUBLE_EQ(s.faults[4].value, rad(sim::kMoonIntrusionPeak_deg));
  EXPECT_EQ(s.faults[5].at_s, 30 * 3600.0);
  EXPECT_DOUBLE_EQ(s.faults[5].value, rad(0.5));
  EXPECT_EQ(s.faults[8].value, 30.0);
  EXPECT_EQ(s.faults[9].value, 0.5);
  EXPECT_DOUBLE_EQ(s.faults[10].value, rad(0.001));
  EXPECT_EQ(s.faults[14].value, -2.0);
}

TEST(ScenarioFaults, NoFaultsByDefault) {
  EXPECT_TRUE(LoadScenarioString("return { extends = 'koreasat_i2' }", "f.lua").faults.empty());
}

TEST(ScenarioFaults, BadKindIsNamedWithItsIndexAndASuggestion) {
  const std::string e = ErrorOf(R"({ { at = "1h", kind = "pivot_stuck" }, { at = "1h", kind = "pivot_stuk" } })");
  EXPECT_NE(e.find("scenario f.lua: faults[2].kind must be one of"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean \"pivot_stuck\"?"), std::string::npos) << e;
}

TEST(ScenarioFaults, MissingValueIsNamed) {
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "earth_sensor_bias", axis = "roll" } })")
                .find("faults[1].value_deg is missing (expected a number, deg)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { kind = "pivot_stuck" } })").find("faults[1].at is missing"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "uplink_delay" } })").find("faults[1].delay_s is missing"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "sensor_intrusion" } })").find("faults[1].body is missing"), std::string::npos);
}

TEST(ScenarioFaults, NegativeDurationAndOtherBadNumbersAreRefused) {
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "pivot_stuck", duration = "-2h" } })")
                .find("faults[1].duration must be a time >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "pivot_stuck", duration = -5 } })").find("it is negative"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = -1, kind = "pivot_stuck" } })").find("faults[1].at must be a time >= 0"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "pivot_stuck", duration = 0 } })").find("faults[1].duration must be a duration > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "wheel_torque_degradation", factor = 1.5 } })")
                .find("faults[1].factor must be in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "pivot_drift", rate_deg_s = 0 } })").find("faults[1].rate_deg_s must be non-zero"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "earth_sensor_bias", axis = "yaw", value_deg = 1 } })").find("faults[1].axis must be one of"),
            std::string::npos);
}

TEST(ScenarioFaults, ParametersOfAnotherKindAreUnknownFields) {
  EXPECT_NE(ErrorOf(R"({ { at = "1h", kind = "pivot_stuck", factor = 2 } })").find("unknown field faults[1].factor"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({ "pivot_stuck" })").find("faults[1] must be a table"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({ at = "1h" })").find("faults must be a list of fault tables"), std::string::npos);
}

}  // namespace
}  // namespace tiltops::scripting
