// Issue 14's scenario fields: the default scenario sits at its slot (116.0° E), a scenario
// whose elements and slot disagree is refused naming both longitudes, stations and beam are
// read in SI, and bad fields are refused with the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "scripting/scenario_loader.hpp"
#include "sim/ephemeris.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {
namespace {

std::string ErrorOf(const std::string& source) {
  try {
    LoadScenarioString(source, "child.lua");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ServiceScenario, DefaultScenarioSitsAtKoreasatsSlot) {
  const sim::Scenario s = LoadScenarioFile(DefaultScenarioPath());
  EXPECT_NEAR(deg(s.orbit.slot_lon_rad), 116.0, 1e-12);
  EXPECT_NEAR(deg(sim::Ephemeris(s.orbit).MeanLongitudeRad(0.0)), 116.0, 0.002);
  ASSERT_EQ(s.service.stations.size(), 3u);
  EXPECT_EQ(s.service.stations[2].name, "seoul_9m");
  EXPECT_EQ(s.service.stations[2].tracking, sim::TrackingMode::kProgram);
  EXPECT_NEAR(deg(s.service.stations[0].lat_rad), 37.5, 1e-12);
  EXPECT_NEAR(deg(s.service.beamwidth_3dB_rad), 3.0, 1e-12);
  EXPECT_FALSE(s.service.target_given);
  EXPECT_NEAR(deg(s.tolerances.pol_error_max_rad), 0.5, 1e-12);
}

TEST(ServiceScenario, ElementsAndSlotThatDisagreeAreRefusedNamingBoth) {
  const std::string e = ErrorOf("return { extends = 'koreasat_i2', orbit = { epoch_utc = '2026-03-20T00:00:00Z' } }");
  EXPECT_NE(e.find("orbit.slot_lon_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("100.8799 deg E"), std::string::npos) << e;  // where the elements put it
  EXPECT_NE(e.find("116"), std::string::npos) << e;
}

TEST(ServiceScenario, ATargetAndStationsAreRead) {
  const sim::Scenario s = LoadScenarioString(R"(return { extends = 'koreasat_i2',
      service = { target = { lat_deg = 37.5, lon_deg = 127.0 }, polarization = { kind = 'linear', angle_deg = 12 } },
      stations = { { name = 'busan', lat_deg = 35.1, lon_deg = 129.0, antenna_diameter_m = 7.3,
                     frequency_GHz = 11.7, tracking = 'step', step_threshold_dB = 0.3 } } })",
                                             "child.lua");
  EXPECT_TRUE(s.service.target_given);
  EXPECT_NEAR(deg(s.service.target_lon_rad), 127.0, 1e-12);
  EXPECT_NEAR(deg(s.service.pol_angle_rad), 12.0, 1e-12);
  ASSERT_EQ(s.service.stations.size(), 1u);  // a list replaces the base's list whole
  EXPECT_EQ(s.service.stations[0].tracking, sim::TrackingMode::kStep);
  EXPECT_DOUBLE_EQ(s.service.stations[0].step_threshold_dB, 0.3);
}

TEST(ServiceScenario, BadStationAndBeamFieldsAreRefusedWithTheFieldNamed) {
  const auto with_station = [](const std::string& fields) {
    return ErrorOf("return { extends = 'koreasat_i2', stations = { { name = 'x', lat_deg = 10, lon_deg = 127, "
                   "antenna_diameter_m = 1.2, frequency_GHz = 12, " + fields + " } } }");
  };
  std::string e = with_station("lat_deg = 95");
  EXPECT_NE(e.find("stations[1].lat_deg must be in [-90, 90], got 95"), std::string::npos) << e;
  e = with_station("antenna_diameter_m = -1");
  EXPECT_NE(e.find("stations[1].antenna_diameter_m must be > 0, got -1"), std::string::npos) << e;
  e = with_station("tracking = 'autotrack'");
  EXPECT_NE(e.find("stations[1].tracking must be one of \"fixed\", \"step\", \"program\", got \"autotrack\""),
            std::string::npos) << e;
  e = with_station("trackng = 'step'");
  EXPECT_NE(e.find("unknown field stations[1].trackng; did you mean tracking?"), std::string::npos) << e;
  e = ErrorOf("return { extends = 'koreasat_i2', service = { beam = { beamwidth_3dB_deg = 0 } } }");
  EXPECT_NE(e.find("service.beam.beamwidth_3dB_deg must be in (0, 90]"), std::string::npos) << e;
  e = ErrorOf("return { extends = 'koreasat_i2', service = { target = { lat_deg = -91, lon_deg = 0 } } }");
  EXPECT_NE(e.find("service.target.lat_deg must be in [-90, 90], got -91"), std::string::npos) << e;
  e = ErrorOf("return { extends = 'koreasat_i2', stations = { { name = 'a b', lat_deg = 1, lon_deg = 2, "
              "antenna_diameter_m = 1, frequency_GHz = 12 } } }");
  EXPECT_NE(e.find("stations[1].name must be a name of letters, digits and _"), std::string::npos) << e;
}

TEST(ServiceScenario, ATargetTheSatelliteCannotSeeIsRefusedWithItsElevation) {
  // On the equator the visible cap from a = 42166.9 km ends where cos γ = Re/a (γ = 81.30°
  // east or west of the slot); the elevation there is atan2(cos γ − Re/a, sin γ).
  const double re = 6378.137, a = 42166.9;
  const double gamma_max = deg(std::acos(re / a));
  const auto at = [](double lat, double lon) {
    return "return { extends = 'koreasat_i2', service = { target = { lat_deg = " + std::to_string(lat) +
           ", lon_deg = " + std::to_string(lon) + " } } }";
  };
  EXPECT_NO_THROW(LoadScenarioString(at(0.0, 116.0 + gamma_max - 0.1), "child.lua"));
  EXPECT_NO_THROW(LoadScenarioString(at(0.0, 116.0 - gamma_max + 0.1), "child.lua"));
  const double beyond = gamma_max + 0.5;
  const double el = deg(std::atan2(std::cos(rad(beyond)) - re / a, std::sin(rad(beyond))));
  std::string e = ErrorOf(at(0.0, 116.0 + beyond));
  EXPECT_NE(e.find("service.target.lat_deg = 0, service.target.lon_deg = "), std::string::npos) << e;
  EXPECT_NE(e.find("must be visible from the slot (116.000 deg E, radius 42166.9 km)"), std::string::npos) << e;
  const std::string want = fmt::format("elevation {:.2f} deg", el);
  EXPECT_NE(e.find(want), std::string::npos) << e << " (want " << want << ")";
  EXPECT_NE(e.find("beyond the Earth's limb"), std::string::npos) << e;
  // Near the pole of the slot's meridian: geodetic latitude 85° is past the limb (81.3° of
  // arc, a little less in geodetic latitude), 80° is not.
  EXPECT_NO_THROW(LoadScenarioString(at(80.0, 116.0), "child.lua"));
  e = ErrorOf(at(85.0, 116.0));
  EXPECT_NE(e.find("service.target.lat_deg = 85"), std::string::npos) << e;
  EXPECT_NE(e.find("below the horizon"), std::string::npos) << e;
  // A quarter of the way round (γ = 90°: −8.60°) and the antipode (straight down: −90°).
  e = ErrorOf(at(0.0, 206.0));
  EXPECT_NE(e.find("elevation -8.60 deg"), std::string::npos) << e;
  e = ErrorOf(at(0.0, -64.0));
  EXPECT_NE(e.find("elevation -90.00 deg"), std::string::npos) << e;
}

}  // namespace
}  // namespace tiltops::scripting
