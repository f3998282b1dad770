// The service's time-only geometry computed ahead on a thread (service/service_lookahead.hpp):
// every frame gets what the inline computation gives, to the bit, whatever order the frames
// come in (in sequence, with gaps, jumping back, off the grid). A monitor with and without
// it: tests/service/service_test.cpp.
#include "service/service_lookahead.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>


namespace tiltops::service {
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

}  // namespace
}  // namespace tiltops::service
