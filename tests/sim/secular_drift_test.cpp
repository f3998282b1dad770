// Facts about the low-precision Sun and Moon (sim/sun_moon), the secular drift of the
// inclination vector and of the longitude (sim/secular_drift) and its independent check, a
// Cowell integration with Sun and Moon point masses and J2 (sim/perturbed_propagator).
#include "sim/secular_drift.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "sim/orbit.hpp"
#include "sim/perturbed_propagator.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

constexpr double kDay = 86400.0;
constexpr double kYear = 365.25 * kDay;
constexpr double kEpoch2026 = 1773964800.0;  // 2026-03-20T00:00:00Z
constexpr double kAu = 149.597870700e9;

double DeclinationDeg(const Eigen::Vector3d& r) { return deg(std::asin(r.z() / r.norm())); }

TEST(SunMoon, SunAtTheEquinoxAndSolstice) {
  // March equinox 2026-03-20 14:46 UTC: declination of date 0; in J2000 axes the equinox has
  // precessed by 26 years · 50.3″ = 0.36° along the ecliptic → |δ| ≤ 0.36° · sin ε = 0.15°.
  const Eigen::Vector3d s = SunPositionEme2000(TtSecondsSinceJ2000(kEpoch2026 + 14.77 * 3600.0));
  EXPECT_NEAR(DeclinationDeg(s), 0.0, 0.16);
  EXPECT_NEAR(DeclinationDeg(MeanOfDateFromEme2000(TtSecondsSinceJ2000(kEpoch2026 + 14.77 * 3600.0)) * s),
              0.0, 0.01);
  EXPECT_NEAR(s.norm() / kAu, 0.9960, 0.0005);  // 2026-03-20: 0.99601 au (Meeus ch. 25)
  // June solstice 2026-06-21 08:24 UTC: δ = ε.
  const double t_sol = kEpoch2026 + (93.0 + 8.4 / 24.0) * kDay;
  EXPECT_NEAR(DeclinationDeg(SunPositionEme2000(TtSecondsSinceJ2000(t_sol))), 23.44, 0.02);
}

TEST(SunMoon, MoonDistanceAndStandstill) {
  // Over a year: perigee 356–370 Mm, apogee 404–407 Mm. 2025 was the major lunar standstill
  // (the Moon's node at the equinox): the declination reaches ε + 5.15° ≈ 28.6° each month.
  double rmin = 1e12, rmax = 0.0, dec_max = 0.0;
  const double t0 = 1735689600.0;  // 2025-01-01
  for (double t = t0; t < t0 + kYear; t += 3600.0) {
    const Eigen::Vector3d m = MoonPositionEme2000(TtSecondsSinceJ2000(t));
    rmin = std::min(rmin, m.norm());
    rmax = std::max(rmax, m.norm());
    dec_max = std::max(dec_max, std::abs(DeclinationDeg(m)));
  }
  EXPECT_GT(rmin, 355.5e6);
  EXPECT_LT(rmin, 358.0e6);
  EXPECT_GT(rmax, 405.5e6);
  EXPECT_LT(rmax, 407.5e6);
  EXPECT_NEAR(dec_max, 28.6, 0.3);
}

TEST(SecularDrift, SunAloneGivesTheHandbookRateOnAnEquatorialOrbit) {
  // Averaged over a year with w = z: dw/dt = 3 μs/(2 n rs³) · ½ sin ε cos ε along +x
  // (toward node 90°), ≈ 0.27°/year for the mean distance 1 AU.
  const double a = 42164.17e3;
  const double n = MeanMotion(a);
  const double eps = rad(23.43929111);
  const double analytic = 3.0 * kMuSun_m3_s2 / (2.0 * n * kAu * kAu * kAu) * 0.5 *
                          std::sin(eps) * std::cos(eps);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int samples = 3652;
  for (int k = 0; k < samples; ++k) {
    mean += CalcOrbitNormalRate(Eigen::Vector3d::UnitZ(), kEpoch2026 + k * kYear / samples, a,
                                {true, false, false});
  }
  mean /= samples;
  EXPECT_NEAR(mean.x() / analytic, 1.0, 0.003);  // e = 0.0167: <r⁻³> = (1 − e²)^−3/2 / a³
  EXPECT_NEAR(mean.y() / analytic, 0.0, 0.002);
  EXPECT_NEAR(deg(analytic) * kYear, 0.269, 0.002);
}

TEST(SecularDrift, LuniSolarRateIn2026NearTheTopOfItsRange) {
  // Third bodies only, one year from 2026-03-20 from an equatorial orbit (the handbook's
  // figure): 0.75–0.95°/year over the lunar node cycle, 2026 near the top (the Moon's node
  // was at the equinox in 2025).
  const std::vector<SecularSample> s =
      PropagateOrbitNormal(Eigen::Vector3d::UnitZ(), kEpoch2026, kEpoch2026 + kYear,
                           42166.9e3, kYear, {true, true, false});
  const double change = deg(std::acos(s.back().w.dot(s.front().w)));
  std::printf("luni-solar drift from i = 0, 2026-03-20 + 1 y: %.4f deg\n", change);
  EXPECT_GT(change, 0.88);
  EXPECT_LT(change, 0.96);
  // Toward node ≈ 90° (the +x axis of the normal's motion).
  const Eigen::Vector3d d = s.back().w - s.front().w;
  EXPECT_NEAR(deg(std::atan2(-d.y(), d.x())), 0.0, 8.0);
}

TEST(SecularDrift, J2RegressesTheNodeAtTheClassicalRate) {
  // dΩ/dt = −3/2 n J2 (re/a)² cos i: −4.9°/year at GEO.
  const double a = 42164.17e3;
  const Eigen::Vector3d w = OrbitNormal(rad(2.0), rad(235.0));
  // At J2000 the pole of date is z.
  const Eigen::Vector3d rate = CalcOrbitNormalRate(w, kJ2000Unix_s, a, {false, false, true});
  const double raan_rate = rate.dot(Eigen::Vector3d::UnitZ().cross(w)) /
                           Eigen::Vector3d::UnitZ().cross(w).squaredNorm();
  const double expected = -1.5 * MeanMotion(a) * kJ2 * std::pow(kEarthRadius_m / a, 2) *
                          std::cos(rad(2.0));
  EXPECT_NEAR(raan_rate / expected, 1.0, 1e-7);  // the pole of date 69 s after J2000
  EXPECT_NEAR(deg(expected) * kYear, -4.91, 0.02);
}

TEST(SecularDrift, TriaxialityStablePointsAndRate) {
  const double a = 42164.17e3;
  const double to_deg_day2 = kRadToDeg * kDay * kDay;
  // Zero at 75.07° E (stable: λ̈ decreasing through it) and 165.07° E (unstable).
  EXPECT_NEAR(CalcTriaxialityLongitudeAccel(rad(75.07), a) * to_deg_day2, 0.0, 2e-5);
  EXPECT_LT(CalcTriaxialityLongitudeAccel(rad(80.0), a), 0.0);
  EXPECT_GT(CalcTriaxialityLongitudeAccel(rad(70.0), a), 0.0);
  // Soop's 0.00168 °/day² peak; at 116° E the satellite accelerates west toward 75° E.
  EXPECT_NEAR(CalcTriaxialityLongitudeAccel(rad(120.07), a) * to_deg_day2, -1.70e-3, 3e-5);
  EXPECT_LT(CalcTriaxialityLongitudeAccel(rad(116.0), a), 0.0);
  EXPECT_NEAR(CalcEastWestDeltaVPerYear(rad(120.07), a), 1.74, 0.03);
}

// The mean orbit normal of the numerical integration over each sidereal day against the
// secular model at the middle of that day.
struct Comparison {
  double max_angle_deg = 0.0;
  double i_num_deg = 0.0, i_sec_deg = 0.0, change_deg = 0.0;
};

Comparison CompareWithCowell(double days) {
  const OrbitElements el{42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  const CartesianState s0 = ElementsToState(el);
  const double t0 = kEpoch2026;
  const double step = 300.0;
  const double window = 287.0 * step;  // one sidereal day within 0.1 %
  Comparison c;
  const std::vector<SecularSample> sec =
      PropagateOrbitNormal(OrbitNormal(el.i_rad, el.raan_rad), t0, t0 + days * kDay, el.a_m,
                           step);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  long k = 0;
  double window_start = t0;
  PropagatePerturbed(s0, t0, t0 + days * kDay, step, {}, [&](double t, const CartesianState& s) {
    if (count > 0 && t - window_start >= window) {
      const Eigen::Vector3d mean = (sum / count).normalized();
      const double t_mid = 0.5 * (window_start + t - step);
      const auto idx = static_cast<std::size_t>(std::lround((t_mid - t0) / step));
      const Eigen::Vector3d& ws = sec.at(idx).w;
      c.max_angle_deg = std::max(c.max_angle_deg, deg(std::acos(std::min(1.0, mean.dot(ws)))));
      double raan = 0.0;
      InclinationAndNode(mean, c.i_num_deg, raan);
      InclinationAndNode(ws, c.i_sec_deg, raan);
      c.i_num_deg = deg(c.i_num_deg);
      c.i_sec_deg = deg(c.i_sec_deg);
      sum.setZero();
      count = 0;
      window_start = t;
    }
    sum += s.r_m.cross(s.v_m_s).normalized();
    ++count;
    ++k;
  });
  c.change_deg = deg(std::acos(sec.back().w.dot(sec.front().w)));
  return c;
}

TEST(SecularDrift, AgreesWithCowellOver30Days) {
  const Comparison c = CompareWithCowell(30.0);
  std::printf("30 d: normal moved %.4f deg; secular vs Cowell (daily mean) max %.5f deg\n",
              c.change_deg, c.max_angle_deg);
  EXPECT_GT(c.change_deg, 0.05);  // the vector did move: 0.8°/year · 30/365 ≈ 0.07°
  EXPECT_LT(c.max_angle_deg, 0.005);
}

TEST(SecularDrift, AgreesWithCowellOverAYearAndTheInclinationFalls) {
  const Comparison c = CompareWithCowell(365.25);
  std::printf("1 y: normal moved %.4f deg; secular vs Cowell max %.5f deg; i %.4f vs %.4f deg\n",
              c.change_deg, c.max_angle_deg, c.i_sec_deg, c.i_num_deg);
  // Sun and Moon 0.75–0.95°/year, J2 adds i · 4.9°/year ≈ 0.17°/year across it.
  EXPECT_GT(c.change_deg, 0.95);
  EXPECT_LT(c.change_deg, 1.15);
  EXPECT_LT(c.max_angle_deg, 0.03);
  // From node 235° the drift toward node ≈ 90° first reduces the inclination.
  EXPECT_LT(c.i_sec_deg, 1.6);
  EXPECT_NEAR(c.i_num_deg, c.i_sec_deg, 0.03);
}

}  // namespace
}  // namespace tiltops::sim
