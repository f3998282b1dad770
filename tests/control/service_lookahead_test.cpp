// The service's time-only geometry computed ahead on a thread (control/service_lookahead.hpp):
// every frame gets what the inline computation gives, to the bit, whatever order the frames
// come in (in sequence, with gaps, jumping back, off the grid).
#include "control/service_lookahead.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "sim/earth.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

// A pure function of t that fills every field the service reads.
void Fake(double t, TimeGeometry& out) {
  out.beam.sat_ecef = Eigen::Vector3d(t, std::sin(t), std::cos(t));
  out.beam.k = Eigen::Vector3d(std::sqrt(t), 1.0 / (1.0 + t), t * t);
  out.stations.resize(2);
  out.stations[0].look.az_rad = std::fmod(t, 7.0);
  out.stations[1].u = Eigen::Vector3d(-t, 2.0 * t, 0.5);
}

bool Same(const TimeGeometry& a, const TimeGeometry& b) {
  auto eq = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return eq(a.beam.sat_ecef, b.beam.sat_ecef) && eq(a.beam.k, b.beam.k) && a.stations.size() == b.stations.size() &&
         eq(a.stations[0].look.az_rad, b.stations[0].look.az_rad) && eq(a.stations[1].u, b.stations[1].u);
}

void ExpectServed(ServiceLookahead& la, double t) {
  const TimeGeometry* g = la.Get(t);
  ASSERT_NE(g, nullptr) << t;
  TimeGeometry inline_g;
  Fake(t, inline_g);
  EXPECT_TRUE(Same(*g, inline_g)) << "t = " << t;
}

TEST(ServiceLookahead, FramesInSequenceAcrossBatches) {
  ServiceLookahead la(2.0, 0.0, Fake);
  const long n = 3 * ServiceLookahead::kBatchFrames + 17;
  for (long k = 0; k < n; ++k) ExpectServed(la, static_cast<double>(k) * 2.0);
  EXPECT_EQ(la.served(), n);
  EXPECT_EQ(la.missed(), 0);
}

TEST(ServiceLookahead, GapsJumpsBackAndFarAhead) {
  ServiceLookahead la(2.0, 100.0, Fake);  // starts at the frame at or after t = 100 s
  for (long k = 50; k < 60; ++k) ExpectServed(la, static_cast<double>(k) * 2.0);
  for (long k = 60; k < 3000; k += 37) ExpectServed(la, static_cast<double>(k) * 2.0);  // telemetry gaps
  ExpectServed(la, 2.0 * 10);        // back, before where it started
  ExpectServed(la, 2.0 * 11);
  ExpectServed(la, 2.0 * 1000000);   // far ahead
  ExpectServed(la, 2.0 * 999999);    // and one back
  EXPECT_EQ(la.missed(), 0);
}

TEST(ServiceLookahead, TimesOffTheGridAreLeftToTheCaller) {
  ServiceLookahead la(2.0, 0.0, Fake);
  EXPECT_EQ(la.Get(3.0), nullptr);
  EXPECT_EQ(la.Get(-2.0), nullptr);
  EXPECT_EQ(la.Get(0.1 + 0.2), nullptr);
  EXPECT_EQ(la.missed(), 3);
  ExpectServed(la, 4.0);
}

TEST(ServiceLookahead, AFailureOnTheWorkerLeavesEveryFrameToTheCaller) {
  ServiceLookahead la(2.0, 0.0, [](double t, TimeGeometry& out) {
    if (t >= 2.0 * ServiceLookahead::kBatchFrames) throw std::runtime_error("no ephemeris there");
    Fake(t, out);
  });
  ExpectServed(la, 2.0);  // the first batch was computed
  EXPECT_EQ(la.Get(2.0 * (ServiceLookahead::kBatchFrames + 1)), nullptr);  // inline from here on
  EXPECT_EQ(la.Get(2.0 * (ServiceLookahead::kBatchFrames + 2)), nullptr);
}

// The paper's orbit at the epoch that puts it at 116° E, and three stations, one of each
// tracking mode (as tests/control/service_test.cpp).
sim::Scenario PaperOrbitWithStations() {
  sim::Scenario s;
  s.orbit.epoch_utc = "2026-03-19T22:59:41Z";
  s.orbit.epoch_unix_s = sim::ParseIsoUtc(s.orbit.epoch_utc);
  s.orbit.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  s.orbit.slot_lon_rad = rad(116.0);
  s.service.beamwidth_3dB_rad = rad(3.0);
  const sim::TrackingMode modes[] = {sim::TrackingMode::kFixed, sim::TrackingMode::kProgram, sim::TrackingMode::kStep};
  for (int i = 0; i < 3; ++i) {
    sim::StationParams st;
    st.name = "seoul" + std::to_string(i);
    st.lat_rad = rad(37.5);
    st.lon_rad = rad(127.0);
    st.alt_m = 50.0;
    st.antenna_diameter_m = 4.5;
    st.frequency_GHz = 12.0;
    st.tracking = modes[i];
    st.loss_limit_dB = 1.0;
    s.service.stations.push_back(st);
  }
  return s;
}

TEST(ServiceLookahead, AMonitorGivesTheSameNumbersWithAndWithoutIt) {
  const sim::Scenario sc = PaperOrbitWithStations();
  ServiceMonitor inline_monitor(sc), ahead(sc);
  ahead.StartLookahead(2.0);
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  long k = 0;
  for (int frame = 0; frame < 4000; ++frame) {
    k += frame % 500 == 499 ? 40 : 1;  // a telemetry gap now and then
    const double t = static_cast<double>(k) * 2.0;
    const Attitude321 truth{rad(0.01) * std::sin(t / 300.0), rad(0.02), rad(-0.03) * std::cos(t / 700.0)};
    const Attitude321 estimate{truth.roll_rad + 1e-5, truth.pitch_rad, truth.yaw_rad - 2e-5};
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
}  // namespace tiltops::control
