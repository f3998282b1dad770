// Facts about control/forecast: on the paper's orbit (node 235°, epoch 2026) the
// inclination first falls (the luni-solar drift points toward node ≈ 90°), reaches a
// minimum a little above 1° before two years, then grows until the pivot the daily plan
// needs, ±(1 + k) i, exceeds the ±4° travel at i ≈ 4/(1 + k) = 3.40°.
#include "control/forecast.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

TEST(Forecast, InclinationFallsThenGrowsUntilThePivotTravelIsExhausted) {
  const sim::Scenario sc = testing::KoreasatScenario();
  ForecastOptions o;
  o.years = 8.0;
  const ForecastResult r = ComputeForecast(sc, o);
  ASSERT_EQ(r.days.size(), static_cast<std::size_t>(std::ceil(8.0 * 365.25)) + 1);
  const double k = kEarthRadius_m / (sc.orbit.elements.a_m - kEarthRadius_m);
  EXPECT_NEAR(r.k, k, 1e-12);
  EXPECT_NEAR(k, 0.178, 0.001);
  const ForecastDay& lo = r.days[r.min_index];
  EXPECT_GT(lo.i_deg, 1.0);
  EXPECT_LT(lo.i_deg, 1.3);
  EXPECT_GT(lo.t_days, 365.0);
  EXPECT_LT(lo.t_days, 2.0 * 365.25);
  EXPECT_LT(r.days[30].i_deg, r.days[0].i_deg);                 // falls first
  EXPECT_GT(r.days.back().i_deg, r.days[0].i_deg + 1.0);         // then grows
  ASSERT_GE(r.first_refusal, 0);
  EXPECT_EQ(r.limit, "pivot travel");
  const ForecastDay& f = r.days[static_cast<std::size_t>(r.first_refusal)];
  EXPECT_NEAR(f.i_deg, 4.0 / (1.0 + k), 0.01);
  EXPECT_GT(f.t_days / 365.25, 4.5);
  EXPECT_LT(f.t_days / 365.25, 6.5);
  // The plan's pivot (exact reference, sampled) is the small-angle ±(1 + k) i.
  for (const ForecastDay& d : r.days) {
    ASSERT_NEAR(d.pivot_needed_deg, d.pivot_analytic_deg, 0.002 * d.pivot_analytic_deg + 2e-3);
  }
  // The day before is still feasible.
  EXPECT_TRUE(r.days[static_cast<std::size_t>(r.first_refusal) - 1].refusal.empty());
  EXPECT_NE(r.verdict.find("pivot travel"), std::string::npos);
}

TEST(Forecast, TheJ2000EquatorMovesTheDateByAboutTwoMonths) {
  const sim::Scenario sc = testing::KoreasatScenario();
  ForecastOptions date, j2000;
  date.years = j2000.years = 7.0;
  date.step_days = j2000.step_days = 2.0;
  j2000.of_date = false;
  const ForecastResult a = ComputeForecast(sc, date);
  const ForecastResult b = ComputeForecast(sc, j2000);
  // The scenario's elements are to the mean equator of the epoch (issue 27): 2° of date,
  // 1.882° to the J2000 equator (26 years of precession of the pole).
  EXPECT_NEAR(a.days[0].i_deg, 2.0, 1e-9);
  EXPECT_NEAR(b.days[0].i_deg, 1.882, 0.001);
  ASSERT_GE(a.first_refusal, 0);
  ASSERT_GE(b.first_refusal, 0);
  const double shift = a.days[static_cast<std::size_t>(a.first_refusal)].t_days -
                       b.days[static_cast<std::size_t>(b.first_refusal)].t_days;
  EXPECT_GT(std::abs(shift), 30.0);
  EXPECT_LT(std::abs(shift), 120.0);
}

TEST(Forecast, TwoBodyTermsOffKeepsTheInclination) {
  const sim::Scenario sc = testing::KoreasatScenario();
  ForecastOptions o;
  o.years = 1.0;
  o.of_date = false;
  o.terms = {false, false, false};
  const ForecastResult r = ComputeForecast(sc, o);
  EXPECT_NEAR(r.days.back().i_deg, r.days.front().i_deg, 1e-9);  // (J2000 equator: 1.882°)
  EXPECT_LT(r.first_refusal, 0);
}

TEST(Forecast, RefusesBadOptions) {
  const sim::Scenario sc = testing::KoreasatScenario();
  ForecastOptions o;
  o.years = -1.0;
  EXPECT_THROW(ComputeForecast(sc, o), std::invalid_argument);
  o.years = 1.0;
  o.step_days = 0.0;
  EXPECT_THROW(ComputeForecast(sc, o), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::control
