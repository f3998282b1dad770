// Facts about service/iess412.cpp: the evaluation reproduces Intelsat's own calculator for a
// published set; W turns with the satellite (360.98564 + LM1 deg/day) as IESS-412 has it; the
// 11 parameters fitted to the project's own ephemeris reproduce it (propagated with the
// IESS-412 formulas) to ≤ 0.005° over 7 days at i = 2°,
// between the fit's samples as well as on them; the parameters mean what they say (LM0 the
// slot, LM1 the drift of a non-synchronous a, the latitude amplitude the inclination).
#include "service/iess412.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/units.hpp"

namespace tiltops::service {
namespace {

sim::OrbitParams PaperOrbit(double i_deg = 2.0) {
  sim::OrbitParams o;
  o.epoch_utc = "2026-03-19T22:59:41Z";
  o.epoch_unix_s = sim::ParseIsoUtc(o.epoch_utc);
  o.elements = {42166.9e3, 0.00007, rad(i_deg), rad(235.28), rad(23.05), rad(20.094)};
  return o;
}

TEST(Iess412, ElevenParametersReproduceTheEphemerisOverSevenDays) {
  const sim::OrbitParams orbit = PaperOrbit();
  const Iess412Fit fit = FitIess412(orbit, 0.0, 7 * 86400.0, 600.0);
  const sim::Ephemeris eph(orbit);
  double worst_lon = 0.0, worst_lat = 0.0;
  for (double t = 0.0; t <= 7 * 86400.0; t += 97.0) {  // off the 600-s fit grid
    const Iess412Position p = EvaluateIess412(fit.elements, orbit.epoch_unix_s + t);
    const sim::SubSatellitePoint q = eph.SubSatelliteAt(t);
    worst_lon = std::max(worst_lon, std::abs(std::remainder(p.lon_deg - deg(q.lon_rad), 360.0)));
    worst_lat = std::max(worst_lat, std::abs(p.lat_deg - deg(q.lat_rad)));
  }
  std::printf("IESS-412 fit over 7 d at i = 2 deg: worst |dlon| %.6f deg, |dlat| %.6f deg\n", worst_lon, worst_lat);
  EXPECT_LE(worst_lon, 0.005);
  EXPECT_LE(worst_lat, 0.005);
  EXPECT_LE(fit.worst_lon_residual_deg, 0.005);
  // LM0 is the slot; LM1 the drift of a = 42166.9 km: −1.5 n Δa/a ≈ −0.035°/day.
  EXPECT_NEAR(fit.elements.LM0, 116.0, 0.02);
  const double a_sync = std::cbrt(kMuEarth_m3_s2 / (kEarthRate_rad_s * kEarthRate_rad_s));
  EXPECT_NEAR(fit.elements.LM1, -1.5 * deg(kEarthRate_rad_s) * 86400.0 * (42166.9e3 - a_sync) / a_sync, 0.002);
  EXPECT_NEAR(std::hypot(fit.elements.LATC, fit.elements.LATS), 2.0, 0.001);
}

TEST(Iess412, TheInclinationTermIsWhatMakesAnInclinedOrbitFit) {
  // At i = 0.1° the libration term is 4e-5°; at 2° it is 0.0175°: a fit without it could
  // not reach 0.005°. Check it is there in the standard's form: the same parameters with the
  // latitude terms zeroed move the longitude by exactly K [½(LATC² − LATS²) sin 2Wt −
  // LATC·LATS cos 2Wt], with W = 360.98564 + LM1 deg/day and the constant amplitudes only.
  const Iess412Fit fit = FitIess412(PaperOrbit(), 0.0, 7 * 86400.0, 600.0);
  Iess412Elements flat = fit.elements;
  flat.LATC = flat.LATC1 = flat.LATS = flat.LATS1 = 0.0;
  const double t = fit.elements.epoch_unix_s + 0.3 * 86400.0;
  const Iess412Position p = EvaluateIess412(fit.elements, t), q = EvaluateIess412(flat, t);
  const double w2 = 2.0 * rad(360.98564 + fit.elements.LM1) * 0.3;
  const double c = fit.elements.LATC, s = fit.elements.LATS;
  EXPECT_NEAR(p.lon_deg - q.lon_deg, (kPi / 360.0) * (0.5 * (c * c - s * s) * std::sin(w2) - c * s * std::cos(w2)), 1e-12);
  // Its size is the paper's Eq. 4 libration (i²/4)·(π/180) at i = 2°: 0.01745°.
  EXPECT_NEAR((kPi / 360.0) * 0.5 * (c * c + s * s), 0.25 * 4.0 * kPi / 180.0, 2e-5);
}

TEST(Iess412, ReproducesIntelsatsOwnCalculator) {
  // A published set (Intelsat spacecraft 4521, epoch 2023-12-04T00:00:00Z) and the position
  // Intelsat's online calculator gives for epoch + 170 h, 301.9191° E 0.0257° N (the values
  // Orekit's IntelsatElevenElementsPropagatorTest checks against; 4 decimals as printed).
  Iess412Elements e;
  e.epoch_unix_s = sim::ParseIsoUtc("2023-12-04T00:00:00Z");
  e.LM0 = 302.0058, e.LM1 = -0.0096, e.LM2 = -0.000629;
  e.LONC = 0.0297, e.LONC1 = -0.0004, e.LONS = -0.0194, e.LONS1 = 0.0007;
  e.LATC = 0.0378, e.LATC1 = -0.0018, e.LATS = -0.0011, e.LATS1 = 0.0015;
  const Iess412Position p = EvaluateIess412(e, e.epoch_unix_s + 170 * 3600.0);
  EXPECT_NEAR(p.lon_deg, 301.9191, 1e-4);
  EXPECT_NEAR(p.lat_deg, 0.0257, 1e-4);
  const Iess412Position p0 = EvaluateIess412(e, e.epoch_unix_s);
  EXPECT_NEAR(p0.lat_deg, 0.0378, 1e-12);  // at the epoch: LATC
}

TEST(Iess412, TheDailyTermsTurnAtTheSatellitesOwnRate) {
  // W = 360.98564 + LM1 deg/day. A drifting set (1°/day) with only LATS = 1° reads, one day
  // after its epoch, sin(361.98564°), not sin(360.98564°): 1° of phase is 0.017° of latitude.
  Iess412Elements e;
  e.LM1 = 1.0;
  e.LATS = 1.0;
  EXPECT_NEAR(EvaluateIess412(e, 86400.0).lat_deg, std::sin(rad(361.98564)), 1e-12);
  EXPECT_GT(std::abs(EvaluateIess412(e, 86400.0).lat_deg - std::sin(rad(360.98564))), 0.017);
}

TEST(Iess412, ALatitudeFittedWithTheEarthsRateAloneMissesWhenAnAcuReadsIt) {
  // Why W matters at i = 2°: fit θ = (LATC + LATC1 t) cos ωt + (LATS + LATS1 t) sin ωt with
  // the Earth's rate ω (what this file did before it followed the standard), hand the
  // numbers to the standard's formula (W = ω + LM1), and the 7-day latitude is off by more
  // than the 0.005° an ACU's 170-h check allows; the fit with the standard's W is within it.
  const sim::OrbitParams orbit = PaperOrbit();
  const Iess412Fit fit = FitIess412(orbit, 0.0, 7 * 86400.0, 600.0);
  const sim::Ephemeris eph(orbit);
  const int n = 7 * 144 + 1;
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  const double w_earth = rad(360.98564);
  for (int k = 0; k < n; ++k) {
    const double t = k / 144.0;
    A.row(k) << std::cos(w_earth * t), t * std::cos(w_earth * t), std::sin(w_earth * t), t * std::sin(w_earth * t);
    b(k) = deg(eph.SubSatelliteAt(t * 86400.0).lat_rad);
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  Iess412Elements wrong = fit.elements;
  wrong.LATC = x(0), wrong.LATC1 = x(1), wrong.LATS = x(2), wrong.LATS1 = x(3);
  double worst_wrong = 0.0, worst_right = 0.0;
  for (double t = 0.0; t <= 7 * 86400.0; t += 300.0) {
    const double truth = deg(eph.SubSatelliteAt(t).lat_rad);
    worst_wrong = std::max(worst_wrong, std::abs(EvaluateIess412(wrong, orbit.epoch_unix_s + t).lat_deg - truth));
    worst_right = std::max(worst_right, std::abs(EvaluateIess412(fit.elements, orbit.epoch_unix_s + t).lat_deg - truth));
  }
  std::printf("latitude over 7 d: Earth-rate fit read by the standard %.4f deg, standard fit %.5f deg\n", worst_wrong,
              worst_right);
  EXPECT_GT(worst_wrong, 0.005);
  EXPECT_LE(worst_right, 0.005);
  EXPECT_GE(fit.iterations, 2);  // W was refined with the fitted drift
  EXPECT_LT(fit.iterations, 20);
}

TEST(Iess412, ATwoBodyOrbitHasConstantLatitudeAmplitudes) {
  // Nothing changes the inclination of a two-body orbit: with the standard's W the fitted
  // rates LATC1, LATS1 are ~0 (they would be ≈ i·LM1 = 1.2e-3 deg/day if the daily terms
  // turned at the Earth's rate and the rates had to absorb the drift's phase), and the
  // amplitude is i: θ = i sin u with u = ω + ν advancing at W (LATC = i sin u0, LATS = i cos u0).
  const sim::OrbitParams orbit = PaperOrbit();
  const Iess412Fit fit = FitIess412(orbit, 0.0, 7 * 86400.0, 600.0);
  // (Not 0: the Earth's pole nods against the inertial orbit by nutation, whose 13.7-day and
  // 27.6-day terms change the latitude amplitude by ~0.2″ a week: 2.6e-5 deg/day measured.)
  EXPECT_LT(std::abs(fit.elements.LATC1), 5e-5);
  EXPECT_LT(std::abs(fit.elements.LATS1), 5e-5);
  const double u0 = std::atan2(fit.elements.LATC, fit.elements.LATS);
  const sim::SubSatellitePoint p0 = sim::Ephemeris(orbit).SubSatelliteAt(0.0);
  EXPECT_NEAR(2.0 * std::sin(u0), deg(p0.lat_rad), 1e-3);
}

TEST(Iess412, RefusesAWindowShorterThanTheParameters) {
  EXPECT_THROW(FitIess412(PaperOrbit(), 0.0, 3600.0, 600.0), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::service
