// Facts about the orbit a secular run flies (sim/secular_orbit): its orbit normal is
// sim/secular_drift's integration, its in-plane motion keeps the mean longitude, and its
// slot longitude stays in the station-keeping box.
#include "sim/secular_orbit.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim/orbit.hpp"
#include "sim/secular_drift.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"
#include "test_helpers.hpp"

namespace tiltops::sim {
namespace {

constexpr double kDay = 86400.0;

// The default scenario's orbit (procedures/scenarios/koreasat_i2.lua).
OrbitParams Koreasat() {
  OrbitParams o;
  o.epoch_utc = "2026-03-19T22:59:41Z";
  o.epoch_unix_s = 1773961181.0;
  o.slot_lon_rad = rad(116.0);
  o.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  return o;
}

double AngleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

TEST(SecularOrbit, NodesAreThePropagatorsSamplesAndHermiteFillsBetweenThem) {
  const OrbitParams o = Koreasat();
  const SecularOrbit orbit(o, o.epoch_unix_s);
  const double t0 = o.epoch_unix_s;
  // The elements are of the epoch's mean equator; the model integrates in EME2000.
  const Eigen::Vector3d w0 =
      MeanOfDateFromEme2000(TtSecondsSinceJ2000(t0)).transpose() * OrbitNormal(o.elements.i_rad, o.elements.raan_rad);
  // At the 12-h nodes: the same RK4 steps, the same numbers.
  const auto nodes = PropagateOrbitNormal(w0, t0, t0 + 60.0 * kDay, o.elements.a_m, 43200.0);
  for (const SecularSample& s : nodes) EXPECT_EIGEN_NEAR(orbit.NormalEme2000At(s.t_unix_s), s.w, 1e-15);
  // Between them (every 3 h, off the nodes): a 15-min RK4 integration, to 1e-7 deg.
  const auto fine = PropagateOrbitNormal(w0, t0, t0 + 60.0 * kDay, o.elements.a_m, 3.0 * 3600.0, {}, 900.0);
  double worst = 0.0;
  for (const SecularSample& s : fine) worst = std::max(worst, AngleBetweenDeg(orbit.NormalEme2000At(s.t_unix_s), s.w));
  EXPECT_LT(worst, 1e-7);
  // The drift is there: about 0.14 deg of turning in 60 days (0.85 deg/year).
  EXPECT_GT(AngleBetweenDeg(orbit.NormalEme2000At(t0 + 60.0 * kDay), w0), 0.08);
  // 60 days cost 120 nodes (plus the one behind the epoch no caller asked for).
  EXPECT_LE(orbit.nodes(), 122u);
}

TEST(SecularOrbit, BackwardFromTheEpochIsTheReverseIntegration) {
  const OrbitParams o = Koreasat();
  const SecularOrbit orbit(o, o.epoch_unix_s);
  const double t_back = o.epoch_unix_s - 10.0 * kDay;
  // Integrating forward from the backward node returns to the epoch's normal.
  const auto there = PropagateOrbitNormal(orbit.NormalEme2000At(t_back), t_back, o.epoch_unix_s,
                                          o.elements.a_m, 10.0 * kDay);
  EXPECT_LT(AngleBetweenDeg(there.back().w, orbit.NormalEme2000At(o.epoch_unix_s)), 1e-9);
  EXPECT_GT(AngleBetweenDeg(orbit.NormalEme2000At(t_back), there.back().w), 0.01);
}

TEST(SecularOrbit, ElementsAreOfDateAndKeepTheMeanLongitude) {
  const OrbitParams o = Koreasat();
  const SecularOrbit orbit(o, o.epoch_unix_s);
  const double t0 = o.epoch_unix_s;
  // At the epoch: the given state (the elements are of date, the mean of the epoch), whose
  // normal in EME2000 is the IAU 2006 precession's transpose of the given one.
  const CartesianState s0 = ElementsToState(o.elements);
  const Eigen::Matrix3d P0 = MeanOfDateFromEme2000(TtSecondsSinceJ2000(t0));
  const CartesianState s0d = ElementsToState(orbit.ElementsAt(t0));
  EXPECT_EIGEN_NEAR(s0d.r_m, s0.r_m, 1e-4);
  EXPECT_EIGEN_NEAR(s0d.v_m_s, s0.v_m_s, 1e-8);
  EXPECT_LT(AngleBetweenDeg(P0 * orbit.NormalEme2000At(t0), OrbitNormal(o.elements.i_rad, o.elements.raan_rad)), 1e-12);
  const OrbitElements e0 = orbit.ElementsAt(t0);
  const double n = kEarthRate_rad_s;  // east–west station keeping: l keeps the Earth's pace
  for (double days : {1.0, 7.25, 30.0, 59.5}) {
    const double t = t0 + days * kDay;
    const OrbitElements e = orbit.ElementsAt(t);
    double i = 0.0, raan = 0.0;
    InclinationAndNode(NormalOfDate(orbit.NormalEme2000At(t), t), i, raan);
    EXPECT_NEAR(e.i_rad, i, 1e-15);
    EXPECT_NEAR(e.raan_rad, raan, 1e-15);
    // Ω + ω (the longitude of perigee) stays; the mean longitude advances at n plus the
    // station-keeping cycle's offset.
    EXPECT_NEAR(std::remainder(e.raan_rad + e.argp_rad - (e0.raan_rad + e0.argp_rad), 2 * kPi), 0.0, 1e-12);
    const double l = e.raan_rad + e.argp_rad + TrueToMeanAnomaly(e.nu_rad, e.e);
    const double l0 = e0.raan_rad + e0.argp_rad + TrueToMeanAnomaly(e0.nu_rad, e0.e);
    const double dl = EastWestCycleOffset(t - t0, orbit.lon_accel_rad_s2()) -
                      EastWestCycleOffset(0.0, orbit.lon_accel_rad_s2());
    EXPECT_NEAR(std::remainder(l - l0 - n * (t - t0) - dl, 2 * kPi), 0.0, 1e-9) << days;
    EXPECT_DOUBLE_EQ(e.a_m, o.elements.a_m);
  }
  // The node moves (J2 regresses it ~4.9 deg/year, the Sun and Moon turn the plane), so the
  // node crossing moves through the day: Ω differs after 60 days by more than a degree.
  EXPECT_GT(std::abs(deg(orbit.ElementsAt(t0 + 60.0 * kDay).raan_rad - e0.raan_rad)), 1.0);
}

TEST(SecularOrbit, StationKeepingCycleStaysInTheBox) {
  const double b = kEastWestBoxHalfWidth_rad;
  const double a = CalcTriaxialityLongitudeAccel(rad(116.0), 42166.9e3);
  ASSERT_LT(a, 0.0);  // 116 E drifts west, toward the stable point at 75 E
  const double period = 4.0 * std::sqrt(b / std::abs(a));
  EXPECT_NEAR(period / kDay, 21.7, 0.3);  // b = 0.05 deg, |λ̈| = 1.7e-3 deg/day²
  EXPECT_NEAR(EastWestCycleOffset(0.0, a), 0.0, 1e-15);  // on the slot at the origin
  double lo = 0.0, hi = 0.0;
  for (double t = -period; t < 3.0 * period; t += 600.0) {
    const double x = EastWestCycleOffset(t, a);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    EXPECT_NEAR(EastWestCycleOffset(t + period, a), x, 1e-12);
  }
  EXPECT_NEAR(lo, -b, 1e-3 * b);  // sampled every 10 min: the edges to 1e-3
  EXPECT_NEAR(hi, b, 1e-3 * b);
  // Between manoeuvres the longitude accelerates at λ̈ (second difference, mid-arc).
  const double h = 3600.0, t = 0.3 * period;
  const double acc = (EastWestCycleOffset(t + h, a) - 2.0 * EastWestCycleOffset(t, a) +
                      EastWestCycleOffset(t - h, a)) / (h * h);
  EXPECT_NEAR(acc / a, 1.0, 1e-6);
  EXPECT_EQ(EastWestCycleOffset(1e5, 0.0), 0.0);  // no acceleration: no drift, no manoeuvres
}

TEST(SecularOrbit, RefusesAnOpenOrbit) {
  OrbitParams o = Koreasat();
  o.elements.e = 1.2;
  EXPECT_THROW(SecularOrbit(o, o.epoch_unix_s), std::invalid_argument);
  const SecularOrbit orbit(Koreasat(), Koreasat().epoch_unix_s);
  EXPECT_THROW(orbit.ElementsAt(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::sim
