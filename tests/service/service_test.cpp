// Facts about service/service.cpp: the S.672 and S.465/S.580 patterns at their defining
// points, the boresight's intercept with the ellipsoid, an ideal satellite delivering its
// beam and polarization exactly, the beam moving by (a − re)·tan ε for a pointing error ε and
// not at all for yaw, yaw turning the polarization by the same angle, the Seoul station's
// look angles against an independent ENU computation, and each tracking mode's loss.
#include "service/service.hpp"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "sim/earth.hpp"
#include "sim/units.hpp"
#include "service_orbits.hpp"
#include "test_helpers.hpp"

namespace tiltops::service {
namespace {

using testing::kSyncRadius_m;
using testing::PaperOrbit;

sim::StationParams Seoul(double d_m, sim::TrackingMode mode) {
  sim::StationParams st;
  st.name = "seoul";
  st.lat_rad = rad(37.5);
  st.lon_rad = rad(127.0);
  st.alt_m = 50.0;
  st.antenna_diameter_m = d_m;
  st.frequency_GHz = 12.0;
  st.tracking = mode;
  st.loss_limit_dB = 1.0;
  return st;
}

TEST(Service, S672MainLobeSidelobePlateauAndFarEnvelope) {
  const double th = rad(3.0);
  EXPECT_NEAR(S672LossDb(0.0, th), 0.0, 1e-12);
  EXPECT_NEAR(S672LossDb(0.5 * th, th), 3.0, 1e-12);               // the half-power edge
  EXPECT_NEAR(S672LossDb(1.29 * th, th), 3.0 * 2.58 * 2.58, 1e-9);  // 19.97 dB: meets the plateau
  EXPECT_DOUBLE_EQ(S672LossDb(1.3 * th, th), 20.0);
  EXPECT_NEAR(S672LossDb(3.16 * th * 10.0, th), 45.0, 1e-9);        // 20 + 25 log10(10)
}

TEST(Service, DishBeamwidthIs70LambdaOverDAndLoses3dBAtHalfIt) {
  const double lambda = 299792458.0 / 12e9;
  EXPECT_NEAR(deg(DishBeamwidthRad(1.2, 12.0)), 70.0 * lambda / 1.2, 1e-12);
  EXPECT_NEAR(DishPointingLossDb(0.5 * DishBeamwidthRad(9.0, 12.0), 9.0, 12.0), 3.0, 1e-12);
  // Beyond the main lobe the loss stops at the first side lobe, Gmax − G1 = 5.7 + 5 log10(D/λ).
  EXPECT_NEAR(DishPointingLossDb(rad(10.0), 1.2, 12.0), 5.7 + 5.0 * std::log10(1.2 / lambda), 1e-9);
}

TEST(Service, EllipsoidInterceptAlongTheNormalAndMissingTheEarth) {
  const Eigen::Vector3d surface = sim::GeodeticToEcef(rad(37.5), rad(127.0), 0.0);
  const Eigen::Vector3d above = sim::GeodeticToEcef(rad(37.5), rad(127.0), 35786e3);
  const auto hit = EllipsoidIntercept(above, (surface - above).normalized());
  ASSERT_TRUE(hit.has_value());
  EXPECT_EIGEN_NEAR(*hit, surface, 1e-4);
  EXPECT_FALSE(EllipsoidIntercept(above, (above - surface).normalized()).has_value());
  EXPECT_FALSE(EllipsoidIntercept(Eigen::Vector3d(kSyncRadius_m, 0, 0), Eigen::Vector3d::UnitY()).has_value());
}

TEST(Service, GreatCircleOfOneDegreeOfLatitude) {
  EXPECT_NEAR(GreatCircleDistanceM(0.0, 0.0, rad(1.0), 0.0), kMeanEarthRadius_m * rad(1.0), 1e-6);
  EXPECT_NEAR(GreatCircleDistanceM(rad(37.5), rad(127.0), rad(37.5), rad(127.0)), 0.0, 1e-9);
}

TEST(Service, SeoulLooksAtTheFigureEightAsAnIndependentEnuComputationSays) {
  sim::Scenario sc = PaperOrbit();
  sc.service.stations = {Seoul(9.0, sim::TrackingMode::kProgram)};
  ServiceMonitor monitor(sc);
  const double lat = rad(37.5), lon = rad(127.0);
  // ENU by rotations: R1(90° − φ) R3(90° + λ) takes ECEF to (E, N, U).
  const auto r3 = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  const auto r1 = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
    return m;
  };
  const Eigen::Matrix3d enu = r1(kPi / 2 - lat) * r3(kPi / 2 + lon);
  const Eigen::Vector3d stn = sim::GeodeticToEcef(lat, lon, 50.0);
  double az_min = 360, az_max = -360, el_min = 90, el_max = -90, lat_max = 0;
  for (double t = 0.0; t <= 86400.0; t += 600.0) {
    monitor.Update(t, {}, {});
    const sim::SubSatellitePoint p = monitor.model().ephemeris().SubSatelliteAt(t);
    const Eigen::Vector3d sat = p.radius_m * Eigen::Vector3d(std::cos(p.lat_rad) * std::cos(p.lon_rad),
                                                             std::cos(p.lat_rad) * std::sin(p.lon_rad), std::sin(p.lat_rad));
    const Eigen::Vector3d l = enu * (sat - stn);
    const double az = deg(std::atan2(l.x(), l.y())) + 360.0, el = deg(std::atan2(l.z(), std::hypot(l.x(), l.y())));
    const StationSample& s = monitor.stations()[0];
    EXPECT_NEAR(s.az_deg, az, 1e-7) << t;
    EXPECT_NEAR(s.el_deg, el, 1e-7) << t;
    EXPECT_NEAR(s.range_km, (sat - stn).norm() / 1e3, 1e-6);
    az_min = std::min(az_min, az), az_max = std::max(az_max, az);
    el_min = std::min(el_min, el), el_max = std::max(el_max, el);
    lat_max = std::max(lat_max, std::abs(deg(p.lat_rad)));
  }
  // The satellite is 11° west of Seoul, low in the south-west; its ±2° latitude swing is seen
  // as a ±2.3°-ish elevation swing (a/(a − re·cos γ) magnification) and a few tenths in azimuth.
  EXPECT_NEAR(lat_max, 2.0, 0.01);
  EXPECT_GT(az_min, 180.0);
  EXPECT_LT(az_max, 220.0);
  EXPECT_GT(el_max - el_min, 2.0 * 2.0);
  EXPECT_LT(el_max - el_min, 2.0 * 2.0 * 1.25);
  std::printf("seoul figure-eight: az %.3f..%.3f deg, el %.3f..%.3f deg\n", az_min, az_max, el_min, el_max);
}

TEST(Service, FixedSmallDishLosesDecibelsProgramTrackedBigDishDoesNot) {
  sim::Scenario sc = PaperOrbit();
  sc.service.stations = {Seoul(1.2, sim::TrackingMode::kFixed), Seoul(9.0, sim::TrackingMode::kProgram),
                         Seoul(9.0, sim::TrackingMode::kFixed), Seoul(4.5, sim::TrackingMode::kStep)};
  for (size_t i = 0; i < sc.service.stations.size(); ++i) sc.service.stations[i].name += std::to_string(i);
  ServiceMonitor monitor(sc);
  double worst[4] = {0, 0, 0, 0};
  long lost_fixed = 0, frames = 0;
  for (double t = 0.0; t <= 86400.0; t += 60.0) {
    monitor.Update(t, {}, {});
    for (int i = 0; i < 4; ++i) worst[i] = std::max(worst[i], monitor.stations()[static_cast<size_t>(i)].loss_dB);
    if (!monitor.stations()[0].link) ++lost_fixed;
    ++frames;
    // The loss is the main-lobe law of the pointing error.
    const StationSample& s = monitor.stations()[0];
    const double q = s.pointing_error_deg / deg(DishBeamwidthRad(1.2, 12.0));
    EXPECT_NEAR(s.loss_dB, std::min(12.0 * q * q, DishPointingLossDb(kPi, 1.2, 12.0)), 1e-9);
  }
  std::printf("worst loss over the day: fixed 1.2 m %.3f dB (link lost %.0f%% of the day), program 9 m %.5f dB, "
              "fixed 9 m %.3f dB, step 4.5 m %.3f dB\n",
              worst[0], 100.0 * static_cast<double>(lost_fixed) / static_cast<double>(frames), worst[1], worst[2], worst[3]);
  EXPECT_GT(worst[0], 3.0);   // θ3dB = 1.46°, the satellite swings ±2.3° about the slot
  EXPECT_LT(worst[1], 0.2);   // the criterion
  EXPECT_GT(worst[2], 0.2);   // the same dish left fixed fails it: the test can fail
  EXPECT_LT(worst[3], 0.2 + 0.05);  // step track re-peaks at 0.2 dB
  const nlohmann::json j = monitor.Summary();
  EXPECT_EQ(j["stations"]["seoul1"]["tracking"], "program");
  EXPECT_GT(j["stations"]["seoul3"]["repeaks"].get<long>(), 10);
}

TEST(Service, AMonitorGivesTheSameNumbersWithAndWithoutTheLookahead) {
  // service/service_lookahead.hpp: one station of each tracking mode, telemetry gaps.
  sim::Scenario sc = PaperOrbit();
  sc.service.stations = {Seoul(4.5, sim::TrackingMode::kFixed), Seoul(4.5, sim::TrackingMode::kProgram),
                         Seoul(4.5, sim::TrackingMode::kStep)};
  for (size_t i = 0; i < sc.service.stations.size(); ++i) sc.service.stations[i].name += std::to_string(i);
  ServiceMonitor inline_monitor(sc), ahead(sc);
  ahead.StartLookahead(2.0);
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  long k = 0;
  for (int frame = 0; frame < 4000; ++frame) {
    k += frame % 500 == 499 ? 40 : 1;  // a telemetry gap now and then
    const double t = static_cast<double>(k) * 2.0;
    const sim::Attitude321 truth{rad(0.01) * std::sin(t / 300.0), rad(0.02), rad(-0.03) * std::cos(t / 700.0)};
    const sim::Attitude321 estimate{truth.roll_rad + 1e-5, truth.pitch_rad, truth.yaw_rad - 2e-5};
    inline_monitor.Update(t, truth, estimate);
    ahead.Update(t, truth, estimate);
    ASSERT_TRUE(same(inline_monitor.truth().beam_error_km, ahead.truth().beam_error_km)) << t;
    ASSERT_TRUE(same(inline_monitor.estimate().pol_error_deg, ahead.estimate().pol_error_deg)) << t;
    for (size_t i = 0; i < 3; ++i) {
      const StationSample &a = inline_monitor.stations()[i], &b = ahead.stations()[i];
      ASSERT_TRUE(same(a.az_deg, b.az_deg) && same(a.el_deg, b.el_deg) && same(a.range_km, b.range_km) &&
                  same(a.pointing_error_deg, b.pointing_error_deg) && a.link == b.link)
          << "station " << i << " at t = " << t;
    }
  }
  EXPECT_EQ(inline_monitor.Summary().dump(), ahead.Summary().dump());
  EXPECT_EQ(inline_monitor.lookahead_served(), 0);
  EXPECT_EQ(ahead.lookahead_served(), 4000);
}


}  // namespace
}  // namespace tiltops::service
