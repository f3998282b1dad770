// The ground's Sun-intrusion forecast against the geometry worked by hand: near an equinox
// the Sun reaches the Earth's limb (α = ρ) at the hour angle H from local midnight where
// cos δ cos H = cos ρ, so a night has two windows whose peaks are 2H/ω☉ apart (ω☉ the
// Sun's rate in the orbit frame, one turn a solar day); at a solstice |δ| > ρ + w and
// there is none.
#include "control/intrusion_forecast.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/koreasat_model.hpp"
#include "sim/faults.hpp"
#include "sim/orbit.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

TEST(IntrusionForecast, TwoSunWindowsANightAtTheEquinoxAtTheLimbHourAngles) {
  const sim::Scenario s = testing::KoreasatScenario();  // epoch 2026-03-20
  const std::vector<IntrusionWindow> w = PredictIntrusionWindows(s, sim::FaultBody::kSun, 0.0, 86400.0);
  ASSERT_EQ(w.size(), 2u);
  // The Sun's declination from the orbit plane (the orbit is inclined: not the equator's).
  const double t_mid = 0.5 * (w[0].peak_s + w[1].peak_s);
  const sim::CartesianState sc = sim::ElementsToState(sim::PropagateElements(s.orbit.elements, t_mid));
  // (The orbit is in the mean equator of its epoch: the EME2000 Sun precessed to it.)
  const Eigen::Vector3d sun = sim::MeanOfDateFromEme2000(sim::TtSecondsSinceJ2000(s.orbit.epoch_unix_s)) *
                              sim::SunPositionEme2000(sim::TtSecondsSinceJ2000(s.orbit.epoch_unix_s + t_mid));
  const double delta = std::asin(sun.normalized().dot(sc.r_m.cross(sc.v_m_s).normalized()));
  const double rho = std::asin(kEarthRadius_m / s.orbit.elements.a_m);
  const double H = std::acos(std::cos(rho) / std::cos(delta));
  const double omega_sun = 2.0 * kPi / 86400.0;
  // 30 s grid: the peaks to a step or two.
  EXPECT_NEAR(w[1].peak_s - w[0].peak_s, 2.0 * H / omega_sun, 90.0);
  for (const IntrusionWindow& x : w) {
    // |α − ρ| < w with α moving at ω☉ (nearly radially at the limb): 2w/ω☉ = 12 min at most.
    EXPECT_GT(x.to_s - x.from_s, 60.0);
    EXPECT_LT(x.to_s - x.from_s, 2.0 * sim::kIntrusionHalfWidth_rad / omega_sun / std::sin(H) + 120.0);
    EXPECT_LE(x.from_s, x.peak_s);
    EXPECT_LE(x.peak_s, x.to_s);
  }
  // The edges are where the weight turns positive, to a second.
  sim::Scenario g = s;
  const sim::FaultModel model(g);
  EXPECT_EQ(model.Intrusion(sim::FaultBody::kSun, w[0].from_s - 2.0).weight, 0.0);
  EXPECT_GT(model.Intrusion(sim::FaultBody::kSun, w[0].from_s + 0.5).weight, 0.0);
}

TEST(IntrusionForecast, NoSunWindowAtTheSolstice) {
  sim::Scenario s = testing::KoreasatScenario();
  s.orbit.epoch_unix_s = 1782043200.0;  // 2026-06-21T12:00Z
  EXPECT_TRUE(PredictIntrusionWindows(s, sim::FaultBody::kSun, 0.0, 2 * 86400.0).empty());
}

TEST(IntrusionForecast, BadIntervalIsRefused) {
  const sim::Scenario s = testing::KoreasatScenario();
  EXPECT_THROW(PredictIntrusionWindows(s, sim::FaultBody::kSun, 100.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::control
