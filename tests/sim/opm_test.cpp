// Facts about sim/opm: the shipped OPMs load; the state-vector and Keplerian forms of one
// orbit give the same elements; an ITRF state of a satellite at rest over the Earth is a
// geostationary orbit in EME2000; malformed and unsupported messages are refused with the
// line number and the keyword.
#include "sim/opm.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/earth.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

const std::string kDir = std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/";

double AngleDiff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

void ExpectSameElements(const OrbitElements& a, const OrbitElements& b, double rel) {
  EXPECT_NEAR(a.a_m / b.a_m, 1.0, rel);
  EXPECT_NEAR(a.e / b.e, 1.0, rel);
  EXPECT_NEAR(a.i_rad / b.i_rad, 1.0, rel);
  EXPECT_NEAR(AngleDiff(a.raan_rad, b.raan_rad) / b.raan_rad, 0.0, rel);
  EXPECT_NEAR(AngleDiff(a.argp_rad, b.argp_rad) / b.argp_rad, 0.0, rel);
  EXPECT_NEAR(AngleDiff(a.nu_rad, b.nu_rad) / b.nu_rad, 0.0, rel);
}

TEST(Opm, ShippedMessagesLoadAndBothFormsAgree) {
  // KOREASAT's message is dated so that its state puts the satellite at the 116.0 deg E slot
  // (a scenario refuses elements more than 0.05 deg from its slot).
  struct Case { const char* name; double epoch_unix_s; const char* epoch_utc; };
  for (const Case& c : {Case{"example_geo.opm", 1773964800.0, "2026-03-20T00:00:00Z"},
                        Case{"koreasat_116e.opm", 1773964723.0, "2026-03-19T23:58:43Z"}}) {
    SCOPED_TRACE(c.name);
    const Opm o = LoadOpmFile(kDir + c.name);
    EXPECT_EQ(o.center_name, "EARTH");
    EXPECT_EQ(o.ref_frame, "EME2000");
    EXPECT_EQ(o.epoch_unix_s, c.epoch_unix_s);
    ASSERT_TRUE(o.has_keplerian);
    ExpectSameElements(OpmElementsFromState(o), OpmElementsFromKeplerian(o), 1e-9);
    const OrbitParams p = OpmToOrbitParams(o);
    EXPECT_EQ(p.epoch_utc, c.epoch_utc);
  }
  const Opm k = LoadOpmFile(kDir + "koreasat_116e.opm");
  EXPECT_EQ(k.object_name, "KOREASAT 1");
  // EME2000: the default scenario's orbit (i = 2°, Ω = 235.28° to the mean equator and
  // equinox of its epoch) rotated back to J2000; precessed to the epoch, those again.
  const OrbitElements el = OpmElementsFromState(k);
  EXPECT_NEAR(deg(el.i_rad), 1.882149813, 1e-8);
  EXPECT_NEAR(deg(el.raan_rad), 232.403498496, 1e-8);
  const OrbitElements of_date = OpmToOrbitParams(k).elements;
  // (The mean equator of 23:58:43, not of 22:59:41: an hour of precession, 0.002″ of the
  // pole, moves the node of a 2° orbit by 0.002″ / sin 2° = 0.06″.)
  EXPECT_NEAR(deg(of_date.i_rad), 2.0, 1e-6);
  EXPECT_NEAR(deg(of_date.raan_rad), 235.28, 5e-5);
  EXPECT_NEAR(deg(of_date.argp_rad), 23.05, 1e-3);  // e = 7e-5: ω is soft
  // The slot: sub-satellite longitude at the epoch, ≈ 116° E (ITRS, IAU 2006/2000A).
  const Eigen::Vector3d r =
      ItrsFromGcrsAtUtc(k.epoch_unix_s, {}) * Eme2000FromGcrs().transpose() * OpmStateEme2000(k).r_m;
  EXPECT_NEAR(deg(std::atan2(r.y(), r.x())), 116.0, 0.5);
}

TEST(Opm, MeanAnomalyAndTheMessagesGmAreHonoured) {
  // The state is the Keplerian block's orbit (a block that contradicts it is refused).
  OrbitElements kep;
  kep.a_m = 42164e3;
  kep.e = 0.005;
  kep.i_rad = rad(1.0);
  kep.raan_rad = rad(10.0);
  kep.argp_rad = rad(20.0);
  kep.nu_rad = MeanToTrueAnomaly(rad(30.0), 0.005);
  const CartesianState s = ElementsToState(kep, 398600.4418e9);
  char state[512];
  std::snprintf(state, sizeof state, "X = %.12f [km]\nY = %.12f\nZ = %.12f\nX_DOT = %.15f\nY_DOT = %.15f\nZ_DOT = %.15f\n",
                s.r_m.x() / 1e3, s.r_m.y() / 1e3, s.r_m.z() / 1e3, s.v_m_s.x() / 1e3, s.v_m_s.y() / 1e3,
                s.v_m_s.z() / 1e3);
  const std::string text =
      "CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2026-03-19T18:00:00\nORIGINATOR = T\n"
      "OBJECT_NAME = S\nOBJECT_ID = 1\nCENTER_NAME = EARTH\nREF_FRAME = GCRF\nTIME_SYSTEM = UTC\n"
      "EPOCH = 2026-03-20T00:00:00.5\n" + std::string(state) +
      "SEMI_MAJOR_AXIS = 42164\nECCENTRICITY = 0.005\nINCLINATION = 1\n"
      "RA_OF_ASC_NODE = 10\nARG_OF_PERICENTER = 20\nMEAN_ANOMALY = 30\nGM = 398600.4418\n";
  const Opm o = ParseOpm(text, "t.opm");
  EXPECT_NEAR(o.keplerian.nu_rad, MeanToTrueAnomaly(rad(30.0), 0.005), 1e-15);
  EXPECT_DOUBLE_EQ(o.epoch_unix_s, 1773964800.5);
  const OrbitParams p = OpmToOrbitParams(o);
  EXPECT_EQ(p.epoch_unix_s, 1773964800.0);  // elements moved back by the 0.5 s
  // p's elements are of the epoch's mean equator; the message's state is GCRF.
  const CartesianState back = ConvertInertialState(ElementsToState(PropagateElements(p.elements, 0.5)),
                                                   InertialFrame::kMeanOfDate, InertialFrame::kGcrf,
                                                   TtSecondsSinceJ2000(o.epoch_unix_s));
  EXPECT_NEAR((back.r_m - o.state.r_m).norm(), 0.0, 1e-5);
}

TEST(Opm, ItrfStateAtRestIsGeostationaryInEme2000) {
  // A satellite fixed over 116° E at the geostationary radius: in EME2000 it moves at ω⊕,
  // so a = (μ/ω⊕²)^(1/3) = 42164.17 km, e ≈ 0, and its plane is the true equator of date,
  // tilted from the J2000 equator by the precession angle θ = 2004.31″ T (0.146° in 2026) and
  // nutation (≤ 9.2″ in obliquity, 17.2″ sin ε in longitude: < 0.005°).
  // (ω⊕ the Earth's inertial rate, dERA/dt; the sidereal rate kEarthRate_rad_s is 7.1e-12 rad/s
  // faster: the precession of the equinox it is measured from.)
  const double a_geo = std::cbrt(kMuEarth_m3_s2 / (kEraRate_rad_s * kEraRate_rad_s));
  const double lon = rad(116.0);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2026-03-19T18:00:00\nORIGINATOR = T\n"
                "OBJECT_NAME = S\nOBJECT_ID = 1\nCENTER_NAME = EARTH\nREF_FRAME = ITRF2014\n"
                "TIME_SYSTEM = UTC\nEPOCH = 2026-03-20T00:00:00\nX = %.9f\nY = %.9f\nZ = 0\n"
                "X_DOT = 0\nY_DOT = 0\nZ_DOT = 0\n",
                a_geo / 1000.0 * std::cos(lon), a_geo / 1000.0 * std::sin(lon));
  const Opm o = ParseOpm(buf, "itrf.opm");
  const OrbitElements el = OpmElementsFromState(o);
  EXPECT_NEAR(el.a_m / 1000.0, 42164.17, 0.01);
  EXPECT_LT(el.e, 1e-12);
  const double T = TtSecondsSinceJ2000(o.epoch_unix_s) / (36525.0 * 86400.0);
  EXPECT_NEAR(deg(el.i_rad), 2004.3109 * T / 3600.0, 5e-3);
}

struct Bad {
  const char* what;
  std::string from, to;  // replace in the good message ("" from: append `to`)
  int line;
  const char* keyword;
};

const std::string kGood =
    "CCSDS_OPM_VERS = 2.0\n"                  // 1
    "CREATION_DATE = 2026-03-19T18:00:00\n"   // 2
    "ORIGINATOR = T\n"                        // 3
    "OBJECT_NAME = S\n"                       // 4
    "OBJECT_ID = 1\n"                         // 5
    "CENTER_NAME = EARTH\n"                   // 6
    "REF_FRAME = EME2000\n"                   // 7
    "TIME_SYSTEM = UTC\n"                     // 8
    "EPOCH = 2026-03-20T00:00:00.000\n"       // 9
    "X = 42164 [km]\n"                        // 10
    "Y = 0 [km]\n"                            // 11
    "Z = 0 [km]\n"                            // 12
    "X_DOT = 0 [km/s]\n"                      // 13
    "Y_DOT = 3.0746 [km/s]\n"                 // 14
    "Z_DOT = 0 [km/s]\n"                      // 15
    "SEMI_MAJOR_AXIS = 42162.182142 [km]\n"   // 16  the state's orbit: at its apogee
    "ECCENTRICITY = 0.0000431158422\n"        // 17  on the x axis, in the equator
    "INCLINATION = 0 [deg]\n"                 // 18
    "RA_OF_ASC_NODE = 0 [deg]\n"              // 19
    "ARG_OF_PERICENTER = 180 [deg]\n"         // 20
    "TRUE_ANOMALY = 180 [deg]\n"              // 21
    "GM = 398600.4418 [km**3/s**2]\n";        // 22

TEST(Opm, TheGoodMessageParses) { EXPECT_NO_THROW(ParseOpm(kGood, "m.opm")); }

TEST(Opm, MalformedAndUnsupportedMessagesAreRefusedWithLineAndKeyword) {
  const std::vector<Bad> bad = {
      {"no version line first", "CCSDS_OPM_VERS = 2.0\n", "", 1, "CREATION_DATE"},
      {"unknown version", "VERS = 2.0", "VERS = 9.9", 1, "CCSDS_OPM_VERS"},
      {"no '='", "ORIGINATOR = T", "ORIGINATOR T", 3, "ORIGINATOR"},
      {"unknown keyword", "OBJECT_ID = 1\n", "OBJECT_ID = 1\nFOO = 3\n", 6, "FOO"},
      {"duplicate keyword", "OBJECT_ID = 1\n", "OBJECT_ID = 1\nOBJECT_ID = 2\n", 6, "OBJECT_ID"},
      {"empty value", "OBJECT_NAME = S", "OBJECT_NAME =", 4, "OBJECT_NAME"},
      {"another centre", "CENTER_NAME = EARTH", "CENTER_NAME = MOON", 6, "CENTER_NAME"},
      {"unsupported frame", "REF_FRAME = EME2000", "REF_FRAME = TOD", 7, "REF_FRAME"},
      {"unsupported time system", "TIME_SYSTEM = UTC", "TIME_SYSTEM = TAI", 8, "TIME_SYSTEM"},
      {"bad month", "EPOCH = 2026-03-20", "EPOCH = 2026-13-20", 9, "EPOCH"},
      {"day-of-year epoch", "EPOCH = 2026-03-20T00:00:00.000", "EPOCH = 2026-079T00:00:00", 9, "EPOCH"},
      {"bad fraction", "EPOCH = 2026-03-20T00:00:00.000", "EPOCH = 2026-03-20T00:00:00.x", 9, "EPOCH"},
      {"not a number", "Y = 0 [km]", "Y = zero [km]", 11, "Y"},
      {"wrong unit", "Z = 0 [km]", "Z = 0 [m]", 12, "Z"},
      {"unbalanced bracket", "X_DOT = 0 [km/s]", "X_DOT = 0 km/s]", 13, "X_DOT"},
      {"missing Z_DOT", "Z_DOT = 0 [km/s]\n", "", 21, "Z_DOT"},  // at the last line read
      {"position inside the Earth", "X = 42164 [km]", "X = 6000 [km]", 10, "X"},
      {"hyperbolic Keplerian", "ECCENTRICITY = 0.0000431158422", "ECCENTRICITY = 1.2", 17, "ECCENTRICITY"},
      {"incomplete Keplerian", "ARG_OF_PERICENTER = 180 [deg]\n", "", 21, "ARG_OF_PERICENTER"},
      {"both anomalies", "TRUE_ANOMALY = 180 [deg]\n", "TRUE_ANOMALY = 180 [deg]\nMEAN_ANOMALY = 0\n", 22, "TRUE_ANOMALY"},
      {"negative GM", "GM = 398600.4418", "GM = -1", 22, "GM"},
      {"inclination out of range", "INCLINATION = 0 [deg]", "INCLINATION = 190 [deg]", 18, "INCLINATION"},
      {"Keplerian in ITRF", "REF_FRAME = EME2000", "REF_FRAME = ITRF2014", 16, "SEMI_MAJOR_AXIS"},
      {"keyword missing before '='", "OBJECT_NAME = S", "= S", 4, "(none)"},
  };
  ASSERT_GE(bad.size(), 20u);
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    std::string text = kGood;
    const auto at = text.find(b.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, b.from.size(), b.to);
    try {
      ParseOpm(text, "m.opm");
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("m.opm:" + std::to_string(b.line) + ": " + b.keyword), std::string::npos) << msg;
    }
  }
}

TEST(Opm, HyperbolicStateVectorIsRefusedWithTheReason) {
  std::string text = kGood.substr(0, kGood.find("SEMI_MAJOR_AXIS"));
  text.replace(text.find("Y_DOT = 3.0746"), 14, "Y_DOT = 5.0000");
  const Opm o = ParseOpm(text, "h.opm");
  try {
    OpmElementsFromState(o);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hyperbolic"), std::string::npos) << e.what();
  }
}

TEST(Opm, MissingFileIsRefused) {
  EXPECT_THROW(LoadOpmFile(kDir + "no_such.opm"), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::sim
