// Facts about the scenario's numbers and orbits (issue 26): every numeric field takes a
// finite value of its documented range and nothing else, whether the value is a number or
// the text of the time grammar; nan, inf, -inf, 1e300 and a step of 1e-300 are refused with
// the field named; -0 is 0. An orbit block given beside an OPM/OEM is a contradiction, and
// a retrograde or below-GEO orbit is refused by the same words as on the OPM routes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;

const std::string kOrbits = std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/";

sim::Scenario Load(const std::string& fields) {
  return LoadScenarioString("return { extends = 'koreasat_i2', " + fields + " }", "n.lua");
}

std::string ErrorOf(const std::string& fields) {
  try {
    Load(fields);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// The hostile values, as Lua expressions.
const std::vector<std::string> kHostile = {"0/0", "math.huge", "-math.huge", "1e300", "-1e300"};

struct Route {
  const char* field;      // what the message names
  std::string (*fields)(const std::string& v);  // the scenario fields with value v
};

const std::vector<Route>& Routes() {
  static const std::vector<Route> r = {
      {"faults[1].at", [](const std::string& v) { return "faults = { { at = " + v + ", kind = 'pivot_stuck' } }"; }},
      {"faults[1].duration",
       [](const std::string& v) { return "faults = { { at = 60, duration = " + v + ", kind = 'pivot_stuck' } }"; }},
      {"duration", [](const std::string& v) { return "duration = " + v; }},
      {"stations[1].frequency_GHz",
       [](const std::string& v) {
         return "stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = 4.5, frequency_GHz = " +
                v + " } }";
       }},
      {"stations[1].antenna_diameter_m",
       [](const std::string& v) {
         return "stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = " + v +
                ", frequency_GHz = 12 } }";
       }},
      {"stations[1].program_step_s",
       [](const std::string& v) {
         return "stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = 4.5, frequency_GHz = 12, "
                "tracking = 'program', program_step_s = " + v + " } }";
       }},
      {"sensors.telemetry_period_s", [](const std::string& v) { return "sensors = { telemetry_period_s = " + v + " }"; }},
      {"spacecraft.wheel.torque_max_Nm",
       [](const std::string& v) { return "spacecraft = { wheel = { torque_max_Nm = " + v + " } }"; }},
      {"control.pivot.first_s", [](const std::string& v) { return "control = { pivot = { first_s = " + v + " } }"; }},
      {"tolerances.settle_s", [](const std::string& v) { return "tolerances = { settle_s = " + v + " }"; }},
      {"integrator.rtol", [](const std::string& v) { return "integrator = { rtol = " + v + " }"; }},
      {"orbit.i_deg", [](const std::string& v) { return "orbit = { i_deg = " + v + " }"; }},
  };
  return r;
}

TEST(ScenarioNumbers, HostileValuesAreRefusedOnEveryNumericRoute) {
  for (const Route& route : Routes()) {
    for (const std::string& v : kHostile) {
      const std::string e = ErrorOf(route.fields(v));
      EXPECT_THAT(e, HasSubstr(route.field)) << route.field << " = " << v;
      EXPECT_THAT(e, HasSubstr("n.lua")) << route.field << " = " << v;
    }
    // The smallest positive double: a step or a time of 1e-300 s is not a period of this model.
  }
  for (const char* tiny : {"1e-300", "4.9e-324"}) {
    EXPECT_THAT(ErrorOf(std::string("sensors = { telemetry_period_s = ") + tiny + " }"), HasSubstr("telemetry_period_s"));
    EXPECT_THAT(ErrorOf(std::string("stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = 4.5, "
                                    "frequency_GHz = ") + tiny + " } }"),
                HasSubstr("frequency_GHz"));
  }
}

TEST(ScenarioNumbers, ATimeAsANumberHasTheRangeOfTheTextForm) {
  const double max = util::kMaxDuration_s;
  // The bound itself is a time; one ulp beyond it is not, as a number or as text.
  EXPECT_EQ(Load("faults = { { at = 315360000, kind = 'pivot_stuck' } }").faults.at(0).at_s, max);
  EXPECT_THAT(ErrorOf("faults = { { at = 315360000 + 315360000 * 2^-52, kind = 'pivot_stuck' } }"),
              HasSubstr("longer than 3650 days"));
  EXPECT_THAT(ErrorOf("faults = { { at = '3651d', kind = 'pivot_stuck' } }"), HasSubstr("longer than 3650 days"));
  EXPECT_THAT(ErrorOf("faults = { { at = 'nan', kind = 'pivot_stuck' } }"), HasSubstr("faults[1].at"));
  EXPECT_THAT(ErrorOf("faults = { { at = '0x10', kind = 'pivot_stuck' } }"), HasSubstr("faults[1].at"));
  EXPECT_THAT(ErrorOf("faults = { { at = -2^-1074, kind = 'pivot_stuck' } }"), HasSubstr("negative"));
  // -0 is 0, and prints as 0.
  const sim::Scenario z = Load("faults = { { at = -0.0, kind = 'pivot_stuck' } }");
  EXPECT_EQ(z.faults.at(0).at_s, 0.0);
  EXPECT_FALSE(std::signbit(z.faults.at(0).at_s));
  const sim::Scenario p = Load("initial = { pitch_deg = -0.0 }");  // any field: -0 is 0
  EXPECT_EQ(p.initial.pitch_rad, 0.0);
  EXPECT_FALSE(std::signbit(p.initial.pitch_rad));
  EXPECT_THAT(ErrorOf("duration = 1e300"), HasSubstr("duration"));
  EXPECT_EQ(Load("duration = 315360000").default_duration_s, max);
}

TEST(ScenarioNumbers, StationFrequencyBounds) {
  const auto station = [](const std::string& f) {
    return "stations = { { name = 's', lat_deg = 37.5, lon_deg = 127, antenna_diameter_m = 4.5, frequency_GHz = " + f +
           " } }";
  };
  EXPECT_EQ(Load(station("300")).service.stations.at(0).frequency_GHz, 300.0);
  EXPECT_EQ(Load(station("0.1")).service.stations.at(0).frequency_GHz, 0.1);
  EXPECT_THAT(ErrorOf(station("300 + 300 * 2^-52")), HasSubstr("stations[1].frequency_GHz must be in [0.1, 300] GHz"));
  EXPECT_THAT(ErrorOf(station("0.09999999999999999")), HasSubstr("frequency_GHz"));
}

TEST(ScenarioOrbit, RetrogradeAndBelowGeoAreRefusedWithTheWordsOfEveryRoute) {
  EXPECT_THAT(ErrorOf("orbit = { i_deg = 170 }"), HasSubstr("is a retrograde orbit"));
  EXPECT_THAT(ErrorOf("orbit = { a_km = 40000 }"), HasSubstr("orbit.a_km must be in [41164, 43164] km"));
  EXPECT_THAT(ErrorOf("orbit = { a_km = 7000 }"), HasSubstr("orbit.a_km must be in [41164, 43164] km"));
}

TEST(ScenarioOrbit, AMessageAndElementsInOneFileAreAContradiction) {
  const std::string opm = "'" + kOrbits + "koreasat_116e.opm'";
  EXPECT_NO_THROW(Load("orbit = { opm = " + opm + " }"));  // the base's elements are superseded
  for (const char* k : {"i_deg = 2", "a_km = 42164", "epoch_utc = '2026-03-20T00:00:00Z'", "e = 0"}) {
    EXPECT_THAT(ErrorOf("orbit = { opm = " + opm + ", " + k + " }"),
                HasSubstr("must be absent when orbit.opm is given")) << k;
  }
}

TEST(ScenarioOrbit, AnOpmKeepsTheScenarioOrbitModel) {
  const std::string opm = "'" + kOrbits + "koreasat_116e.opm'";
  const sim::Scenario s = Load("orbit = { opm = " + opm + ", model = 'secular' }");
  EXPECT_EQ(s.orbit.model, sim::OrbitModel::kSecular);
}

}  // namespace
}  // namespace tiltops::scripting
