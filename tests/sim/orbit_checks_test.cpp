// Facts about sim/orbit_checks (issue 26): one set of physical checks for an orbit, whatever
// route it comes by. Each bad orbit is fed as scenario elements (CheckOrbit, which
// CheckScenarioBounds calls), as an OPM (ParseOpm + OpmToOrbitParams: --opm, orbit = { opm },
// orbit update, orbit.update()) and as an OEM (orbit = { oem }), and refused by every route
// with the same words. An OPM whose parts contradict one another, or that holds what the
// reader does not support, is refused by name.
#include "sim/orbit_checks.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/oem.hpp"
#include "sim/opm.hpp"
#include "sim/orbit.hpp"
#include "sim/scenario_validation.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kEpoch = 1773964800.0;  // 2026-03-20T00:00:00Z

OrbitElements Elements(double a_km, double e, double i_deg, double nu_deg = 30.0) {
  OrbitElements el;
  el.a_m = a_km * 1000.0;
  el.e = e;
  el.i_rad = rad(i_deg);
  el.raan_rad = rad(10.0);
  el.argp_rad = rad(20.0);
  el.nu_rad = rad(nu_deg);
  return el;
}

std::string Header() {
  return "CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2026-03-20T00:00:00\nORIGINATOR = TEST\nOBJECT_NAME = SAT\n"
         "OBJECT_ID = 2026-001A\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\n"
         "EPOCH = 2026-03-20T00:00:00.000\n";
}

std::string StateLines(const CartesianState& s) {
  return fmt::format("X = {:.12f} [km]\nY = {:.12f} [km]\nZ = {:.12f} [km]\nX_DOT = {:.15f} [km/s]\n"
                     "Y_DOT = {:.15f} [km/s]\nZ_DOT = {:.15f} [km/s]\n",
                     s.r_m.x() / 1e3, s.r_m.y() / 1e3, s.r_m.z() / 1e3, s.v_m_s.x() / 1e3, s.v_m_s.y() / 1e3,
                     s.v_m_s.z() / 1e3);
}

std::string KeplerLines(const OrbitElements& el) {
  return fmt::format("SEMI_MAJOR_AXIS = {:.9f} [km]\nECCENTRICITY = {:.12f}\nINCLINATION = {:.12f} [deg]\n"
                     "RA_OF_ASC_NODE = {:.12f} [deg]\nARG_OF_PERICENTER = {:.12f} [deg]\nTRUE_ANOMALY = {:.12f} [deg]\n"
                     "GM = 398600.4418 [km**3/s**2]\n",
                     el.a_m / 1e3, el.e, deg(el.i_rad), deg(el.raan_rad), deg(el.argp_rad), deg(el.nu_rad));
}

std::string OpmOf(const OrbitElements& el) { return Header() + StateLines(ElementsToState(el)); }

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadOrbit {
  const char* what;
  OrbitElements el;
  const char* words;  // what every route says
};

std::vector<BadOrbit> BadOrbits() {
  return {
      {"low Earth orbit", Elements(7000.0, 0.001, 2.0), "orbit.a_km must be in [41164, 43164] km"},
      {"below GEO", Elements(40000.0, 0.0, 2.0), "orbit.a_km must be in [41164, 43164] km"},
      {"above GEO", Elements(45000.0, 0.0, 2.0), "orbit.a_km must be in [41164, 43164] km"},
      {"perigee inside the Earth", Elements(42164.0, 0.9, 2.0, 180.0), "the perigee a·(1 − e)"},
      {"eccentric", Elements(42164.0, 0.2, 2.0), "orbit.e must be in [0, 0.01]"},
      {"retrograde", Elements(42164.0, 0.0002, 170.0), "is a retrograde orbit"},
      {"steeply inclined", Elements(42164.0, 0.0002, 30.0), "orbit.i_deg must be in [0, 15] deg"},
  };
}

TEST(OrbitChecks, AGoodGeosynchronousOrbitPassesEveryRoute) {
  OrbitParams p;
  p.epoch_unix_s = kEpoch;
  p.epoch_utc = "2026-03-20T00:00:00Z";
  p.elements = Elements(42164.0, 0.0002, 2.0);
  EXPECT_TRUE(CheckOrbit(p).empty());
  EXPECT_NO_THROW(OpmToOrbitParams(ParseOpm(OpmOf(p.elements), "good.opm")));
  Oem oem;
  oem.states.push_back({kEpoch, ElementsToState(p.elements)});
  EXPECT_NO_THROW(OemToOrbitParams(oem, "good.oem"));
}

TEST(OrbitChecks, EveryBadOrbitIsRefusedByEveryRouteWithTheSameWords) {
  for (const BadOrbit& b : BadOrbits()) {
    SCOPED_TRACE(b.what);
    OrbitParams p;
    p.epoch_unix_s = kEpoch;
    p.elements = b.el;
    // The scenario's orbit block (CheckScenarioBounds runs CheckOrbit).
    std::string all;
    for (const std::string& m : CheckOrbit(p)) all += m + "\n";
    EXPECT_THAT(all, HasSubstr(b.words));
    // An OPM: run --opm, orbit = { opm = ... }, orbit update, orbit.update().
    const std::string opm = ErrorOf([&] { OpmToOrbitParams(ParseOpm(OpmOf(b.el), "bad.opm")); });
    EXPECT_THAT(opm, HasSubstr(b.words));
    EXPECT_THAT(opm, ::testing::StartsWith("bad.opm: "));
    // An OEM: orbit = { oem = ... }.
    Oem oem;
    oem.states.push_back({kEpoch, ElementsToState(b.el)});
    EXPECT_THAT(ErrorOf([&] { OemToOrbitParams(oem, "bad.oem"); }), HasSubstr(b.words));
  }
}

TEST(OrbitChecks, AnOrbitInsideTheEarthIsRefusedOnEveryRoute) {
  const OrbitElements inside = Elements(6000.0, 0.0, 2.0);
  OrbitParams p;
  p.elements = inside;
  EXPECT_THAT(CheckOrbit(p).front(), HasSubstr("the perigee"));
  EXPECT_THAT(ErrorOf([&] { ParseOpm(OpmOf(inside), "in.opm"); }), HasSubstr("inside the Earth"));
  EXPECT_THAT(ErrorOf([&] {
                ParseOem("CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\n"
                         "TIME_SYSTEM = UTC\nMETA_STOP\n2026-03-20T00:00:00.000 6000 0 0 0 7 0\n",
                         "in.oem");
              }),
              HasSubstr("in.oem:7: the state"));
}

TEST(OrbitChecks, AMessageOrbitKeepsTheScenarioModelAndSlot) {
  OrbitParams scenario;
  scenario.epoch_unix_s = kEpoch;
  scenario.epoch_utc = "2026-03-20T00:00:00Z";
  scenario.elements = Elements(42164.0, 0.0002, 2.0);
  scenario.model = OrbitModel::kSecular;
  const OrbitParams message = OpmToOrbitParams(ParseOpm(OpmOf(scenario.elements), "m.opm"));
  EXPECT_EQ(message.model, OrbitModel::kTwoBody);  // an OPM has no model: the scenario's stays
  const OrbitParams adopted = AdoptMessageOrbit(scenario, message, "m.opm");
  EXPECT_EQ(adopted.model, OrbitModel::kSecular);
  EXPECT_EQ(adopted.elements.a_m, message.elements.a_m);
  // A slot: the message must keep it.
  OrbitParams with_slot = scenario;
  with_slot.slot_lon_rad = 0.0;
  const std::string mismatch = CheckSlot(message, 0.0);
  if (!mismatch.empty()) {
    EXPECT_THAT(ErrorOf([&] { AdoptMessageOrbit(with_slot, message, "m.opm"); }), HasSubstr("m.opm: the orbit must keep the slot"));
  }
  // The slot the message's own longitude gives is kept.
  OrbitParams own = scenario;
  own.slot_lon_rad = rad(0.0);
  for (double lon = -180.0; lon < 180.0; lon += 0.01) {
    if (CheckSlot(message, rad(lon)).empty()) {
      own.slot_lon_rad = rad(lon);
      break;
    }
  }
  EXPECT_NO_THROW(AdoptMessageOrbit(own, message, "m.opm"));
  EXPECT_FALSE(CheckSlot(message, own.slot_lon_rad + rad(1.0)).empty());
}

TEST(Opm, AKeplerianBlockThatContradictsTheStateIsRefused) {
  const OrbitElements el = Elements(42164.0, 0.0002, 2.0);
  const std::string state = StateLines(ElementsToState(el));
  EXPECT_NO_THROW(ParseOpm(Header() + state + KeplerLines(el), "same.opm"));
  OrbitElements other = el;
  other.i_rad = rad(3.0);  // another orbit
  EXPECT_THAT(ErrorOf([&] { ParseOpm(Header() + state + KeplerLines(other), "c.opm"); }),
              HasSubstr("the Keplerian elements contradict the state vector"));
  other = el;
  other.a_m += 5000.0;  // 5 km of semi-major axis
  EXPECT_THAT(ErrorOf([&] { ParseOpm(Header() + state + KeplerLines(other), "c.opm"); }),
              HasSubstr("c.opm:16: SEMI_MAJOR_AXIS"));
  other = el;
  other.nu_rad += rad(0.1);  // the satellite 74 km further along
  EXPECT_THROW(ParseOpm(Header() + state + KeplerLines(other), "c.opm"), std::invalid_argument);
}

TEST(Opm, ManeuversAreRefusedByNameAndCovarianceMustBeNumbers) {
  const std::string good = OpmOf(Elements(42164.0, 0.0002, 2.0));
  EXPECT_THAT(ErrorOf([&] { ParseOpm(good + "MAN_EPOCH_IGNITION = 2026-03-20T01:00:00\nMAN_DURATION = 10 [s]\n", "m.opm"); }),
              HasSubstr("m.opm:16: MAN_EPOCH_IGNITION is a maneuver; maneuvers are not supported"));
  std::string cov = "COV_REF_FRAME = EME2000\n";
  const char* names[] = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"};
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) cov += fmt::format("C{}_{} = {}\n", names[i], names[j], i == j ? "1.0e-3" : "0.0");
  }
  const Opm with_cov = ParseOpm(good + cov, "cov.opm");
  EXPECT_EQ(with_cov.covariance_terms, 21);
  for (const char* garbage : {"abc", "nan", "inf", "0x1p3", "1e400", "12abc"}) {
    std::string bad = cov;
    const auto at = bad.find("CY_X = 0.0");
    bad.replace(at, 10, std::string("CY_X = ") + garbage);
    EXPECT_THAT(ErrorOf([&] { ParseOpm(good + bad, "cov.opm"); }), HasSubstr("CY_X (covariance) must be a number")) << garbage;
  }
  std::string partial = cov.substr(0, cov.find("CY_Y"));  // 2 of 21 terms
  EXPECT_THAT(ErrorOf([&] { ParseOpm(good + partial, "cov.opm"); }), HasSubstr("the lower triangle of a 6x6 matrix has 21"));
}

TEST(Opm, NumbersFollowTheOneDecimalGrammar) {
  const std::string good = OpmOf(Elements(42164.0, 0.0002, 2.0));
  for (const char* bad : {"nan", "inf", "-inf", "1e300", "0x1p3", "12abc", "1e400"}) {
    std::string text = good;
    const auto at = text.find("Z = ");
    text.replace(at, text.find('\n', at) - at, std::string("Z = ") + bad + " [km]");
    EXPECT_THROW(ParseOpm(text, "n.opm"), std::invalid_argument) << bad;
  }
  std::string text = good;
  const auto at = text.find("Z_DOT = ");
  text.replace(at, text.find('\n', at) - at, "Z_DOT = -0 [km/s]");
  EXPECT_NO_THROW(ParseOpm(text, "n.opm"));
}

TEST(Oem, MetadataAndNumbersAreRequired) {
  const std::string state = "2026-03-20T00:00:00.000 42164 0 0 0 3.07 0\n";
  const std::string meta = "META_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nMETA_STOP\n";
  EXPECT_NO_THROW(ParseOem("CCSDS_OEM_VERS = 2.0\n" + meta + state, "g.oem"));
  EXPECT_THAT(ErrorOf([&] { ParseOem("CCSDS_OEM_VERS = 2.0\n" + state, "x.oem"); }), HasSubstr("outside a data section"));
  EXPECT_THAT(ErrorOf([&] { ParseOem("CCSDS_OEM_VERS = 2.0\nMETA_START\nMETA_STOP\n" + state, "x.oem"); }),
              HasSubstr("x.oem:3: META_STOP: the metadata lacks CENTER_NAME"));
  EXPECT_THAT(ErrorOf([&] {
                ParseOem("CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nMETA_STOP\n" + state,
                         "x.oem");
              }),
              HasSubstr("lacks TIME_SYSTEM"));
  EXPECT_THAT(ErrorOf([&] { ParseOem("CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\n", "x.oem"); }),
              HasSubstr("META_STOP missing"));
  EXPECT_THAT(ErrorOf([&] { ParseOem("CCSDS_OEM_VERS = 2.0\n" + meta + "COVARIANCE_START\n", "x.oem"); }),
              HasSubstr("covariance blocks are not supported"));
  EXPECT_THAT(ErrorOf([&] { ParseOem("CCSDS_OEM_VERS = 2.0\n" + meta + "FOO = 1\n" + state, "x.oem"); }),
              HasSubstr("FOO is outside the metadata"));
  for (const char* bad : {"nan", "inf", "1e300", "0x1p3", "12abc"}) {
    EXPECT_THROW(ParseOem("CCSDS_OEM_VERS = 2.0\n" + meta + "2026-03-20T00:00:00.000 42164 0 " + bad + " 0 3.07 0\n", "n.oem"),
                 std::invalid_argument)
        << bad;
  }
}

}  // namespace
}  // namespace tiltops::sim
