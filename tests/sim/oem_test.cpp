// Facts about sim/oem: a written OEM reads back to the same states; bad messages are
// refused with line numbers.
#include "sim/oem.hpp"

#include "sim/earth_orientation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

TEST(Oem, WrittenEphemerisReadsBack) {
  OrbitParams o;
  o.epoch_unix_s = 1773964800.25;
  o.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  const std::vector<OemState> eph = TwoBodyEphemeris(o, 86400.0, 600.0);
  ASSERT_EQ(eph.size(), 145u);
  const std::string text = WriteOem({"KOREASAT 1", "1995-041A", "TILTOPS", ""}, eph);
  EXPECT_NE(text.find("REF_FRAME = EME2000"), std::string::npos);
  const Oem back = ParseOem(text, "k.oem");
  EXPECT_EQ(back.meta.object_name, "KOREASAT 1");
  ASSERT_EQ(back.states.size(), eph.size());
  for (std::size_t k = 0; k < eph.size(); ++k) {
    EXPECT_NEAR(back.states[k].t_unix_s, eph[k].t_unix_s, 1e-6);
    EXPECT_NEAR((back.states[k].state.r_m - eph[k].state.r_m).norm(), 0.0, 1e-6);
    EXPECT_NEAR((back.states[k].state.v_m_s - eph[k].state.v_m_s).norm(), 0.0, 1e-9);
  }
  // The orbit it holds: the same elements, in EME2000 (the orbit's are of its epoch's mean
  // equator: 26 years of precession tilt it by up to 0.15°).
  const OrbitElements el = StateToElements(back.states.front().state);
  const CartesianState mean = ConvertInertialState(back.states.front().state, InertialFrame::kEme2000,
                                                   InertialFrame::kMeanOfDate, TtSecondsSinceJ2000(o.epoch_unix_s));
  EXPECT_NEAR(StateToElements(mean).i_rad, o.elements.i_rad, 1e-12);
  EXPECT_GT(std::abs(el.i_rad - o.elements.i_rad), rad(0.01));
}

// The orbit an OEM holds: its first state gives back the elements it was written from,
// also when the first epoch has a fractional second (moved to the whole second, as OPM).
TEST(Oem, FirstStateGivesTheOrbitBack) {
  OrbitParams o;
  o.epoch_unix_s = 1773964800.0;
  o.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  const Oem back = ParseOem(WriteOem({}, TwoBodyEphemeris(o, 3600.0, 600.0)), "o.oem");
  const OrbitParams p = OemToOrbitParams(back, "o.oem");
  EXPECT_EQ(p.epoch_unix_s, o.epoch_unix_s);
  EXPECT_EQ(p.epoch_utc, "2026-03-20T00:00:00Z");
  EXPECT_NEAR(p.elements.a_m, o.elements.a_m, 1e-4);
  EXPECT_NEAR(p.elements.e, o.elements.e, 1e-12);
  EXPECT_NEAR(p.elements.i_rad, o.elements.i_rad, 1e-12);
  EXPECT_NEAR(p.elements.raan_rad, o.elements.raan_rad, 1e-12);
  // ω and ν separately are ill-conditioned at e ~ 1e-4; their sum (argument of latitude) is not.
  EXPECT_NEAR(std::remainder(p.elements.argp_rad + p.elements.nu_rad - o.elements.argp_rad - o.elements.nu_rad, 2 * kPi), 0.0, 1e-11);
  // A half-second first epoch: the orbit at the whole second before it, i.e. the same motion.
  OrbitParams h = o;
  h.epoch_unix_s += 0.5;
  const OrbitParams q = OemToOrbitParams(ParseOem(WriteOem({}, TwoBodyEphemeris(h, 600.0, 600.0)), "h.oem"), "h.oem");
  EXPECT_EQ(q.epoch_unix_s, o.epoch_unix_s);
  const CartesianState a = ElementsToState(PropagateElements(q.elements, 0.5));
  const CartesianState b = ElementsToState(h.elements);
  EXPECT_NEAR((a.r_m - b.r_m).norm(), 0.0, 1e-3);
  // An escaping first state is refused naming the source.
  Oem escape = back;
  escape.states.front().state.v_m_s *= 2.0;
  try {
    OemToOrbitParams(escape, "x.oem");
    ADD_FAILURE() << "a hyperbolic first state was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x.oem (first state vector)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OemToOrbitParams(Oem{}, "e.oem"), std::invalid_argument);
  EXPECT_THROW(LoadOemFile("/nonexistent/none.oem"), std::invalid_argument);
}

TEST(Oem, BadMessagesAreRefusedWithTheLine) {
  const std::string good =
      "CCSDS_OEM_VERS = 2.0\nMETA_START\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\n"
      "TIME_SYSTEM = UTC\nMETA_STOP\n2026-03-20T00:00:00.000 42164 0 0 0 3.07 0\n";
  EXPECT_NO_THROW(ParseOem(good, "g.oem"));
  const auto refused = [](const std::string& text, const std::string& where) {
    try {
      ParseOem(text, "b.oem");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(where) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused(good + "2026-03-20T00:00:00.000 1 2 3 4 5 6\n", "b.oem:8: EPOCH"));
  EXPECT_TRUE(refused(good + "2026-03-20T00:10:00.000 1 2 3\n", "b.oem:8:"));
  std::string moon = good;
  moon.replace(moon.find("EARTH"), 5, "MOON");
  EXPECT_TRUE(refused(moon, "b.oem:3: CENTER_NAME"));
  EXPECT_TRUE(refused("META_START\n", "CCSDS_OEM_VERS"));
  EXPECT_THROW(WriteOem({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::sim
