// The continuous pivot feed-forward (control.pivot.mode = "continuous"): the pulse law
// against its definition, and a session whose pivot follows the ideal profile
// γ* = ψ̇_ref/ω0 − φ_ref computed independently by PivotController::IdealPivot.
#include "control/pivot_feed_forward.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/session.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

class PivotFeedForwardTest : public ::testing::Test {
 protected:
  sim::Scenario scenario = testing::KoreasatScenario();
  ReferenceModel reference{scenario.orbit, kEarthRate_rad_s};
  PivotController pivot{10.0, 0.0, 110.0, kEarthRate_rad_s};
};

TEST_F(PivotFeedForwardTest, OnTheProfileTheRateIsTheSecantOfGammaStar) {
  const double t = 5000.0, dt = 60.0;
  const double g0 = pivot.IdealPivot(t, reference), g1 = pivot.IdealPivot(t + dt, reference);
  ASSERT_GT(std::abs(g1 - g0), 1e-9);  // the profile moves at i = 2°
  const PivotFeedForwardStep s = CalcPivotFeedForward(t, dt, 0.0, g0, pivot, reference);
  EXPECT_NEAR(s.rate_rad_s, (g1 - g0) / dt, 1e-18);
  EXPECT_DOUBLE_EQ(s.duration_s, dt);
  EXPECT_DOUBLE_EQ(s.target_rad, g1);
  EXPECT_NEAR(s.delta_rad, s.rate_rad_s * s.duration_s, 1e-18);
  const PivotFeedForwardStep p = PredictPivotFeedForward(t, dt, 0.0, pivot, reference);
  EXPECT_DOUBLE_EQ(p.delta_rad, s.delta_rad);
}

TEST_F(PivotFeedForwardTest, AnOffsetIsRemovedInOneUpdateAndTheDelayShortensThePulse) {
  const double t = 5000.0, dt = 60.0, delay = 12.0, off = rad(0.3);
  const double g_arrival = pivot.IdealPivot(t + delay, reference);
  const PivotFeedForwardStep s = CalcPivotFeedForward(t, dt, delay, g_arrival + off, pivot, reference);
  EXPECT_DOUBLE_EQ(s.duration_s, dt - delay);
  // Where the pulse ends: on γ* at the next update, whatever the offset it started from.
  EXPECT_NEAR(g_arrival + off + s.rate_rad_s * s.duration_s, pivot.IdealPivot(t + dt, reference), 1e-15);
  const PivotFeedForwardStep p = PredictPivotFeedForward(t, dt, delay, pivot, reference);
  EXPECT_NEAR(s.delta_rad - p.delta_rad, -off, 1e-15);
}

TEST(PivotFeedForwardSession, ThePivotFollowsTheIdealProfile) {
  sim::Scenario s = testing::KoreasatScenario();
  s.control.pivot.mode = sim::PivotMode::kContinuous;
  s.control.pivot.update_s = 60.0;
  s.control.feedback = sim::FeedbackSource::kTruth;
  s.initial.pivot_rad = 0.0;  // off the profile at the start: the first update removes it
  Session session(s);
  const PivotController& pc = session.pivot_controller();
  const double first = s.control.pivot.first_s, dt = s.control.pivot.update_s;
  ASSERT_GT(std::abs(pc.IdealPivot(first, session.reference())), rad(0.01));
  double worst_edge = 0.0, worst_mid = 0.0;
  // Six hours: at each update the pivot is on γ*; halfway (from the second pulse on) it is on the chord, within
  // Δ²/8 · max|γ̈*| (≈ 1e-5 deg at one day's period) of the curve.
  for (int k = 1; k <= 360; ++k) {
    const double edge = first + k * dt;
    ASSERT_TRUE(session.AdvanceTo(edge - 0.5 * dt).ok());
    const double off_mid = std::abs(session.truth().state()(sim::kPivot) - pc.IdealPivot(session.time(), session.reference()));
    if (k == 1) {
      EXPECT_GT(deg(off_mid), 0.1);  // the first pulse is still removing the initial offset
    } else {
      worst_mid = std::max(worst_mid, off_mid);
    }
    ASSERT_TRUE(session.AdvanceTo(edge).ok());
    worst_edge = std::max(worst_edge, std::abs(session.truth().state()(sim::kPivot) -
                                               pc.IdealPivot(session.time(), session.reference())));
  }
  EXPECT_LT(deg(worst_edge), 1e-6);
  EXPECT_LT(deg(worst_mid), 1e-4);
  EXPECT_GT(deg(worst_mid), 0.0);
  // One feed-forward step per update, all executed, no pairs.
  int executed = 0, other = 0;
  for (const Command& c : session.queue().retained()) {
    if (c.kind == CommandKind::kPivotPair) ++other;
    if (c.kind != CommandKind::kPivotStep) continue;
    if (c.state == CommandState::kExecuted) {
      ++executed;
    } else if (c.state != CommandState::kPlanned) {
      ++other;
      ADD_FAILURE() << "#" << c.id << " " << ToString(c.state) << ": " << c.reason;
    }
  }
  EXPECT_EQ(other, 0);
  EXPECT_EQ(executed, 361);  // at first_s and at each of the 360 updates after it
}

TEST(PivotFeedForwardSession, WithAnUplinkDelayEveryPulseStillFits) {
  sim::Scenario s = testing::KoreasatScenario();
  s.control.pivot.mode = sim::PivotMode::kContinuous;
  s.control.pivot.update_s = 120.0;
  s.control.uplink_delay_s = 7.0;
  Session session(s);
  const double end = s.control.pivot.first_s + 60 * 120.0;  // an update: the last pulse just ended
  ASSERT_TRUE(session.AdvanceTo(end).ok());
  int executed = 0;
  for (const Command& c : session.queue().retained()) {
    if (c.kind != CommandKind::kPivotStep) continue;
    EXPECT_TRUE(c.state == CommandState::kExecuted || c.is_open()) << "#" << c.id << ": " << c.reason;
    if (c.state == CommandState::kExecuted) {
      ++executed;
      EXPECT_NEAR(c.t_executed - c.t_sent, 7.0, 1e-9);
      EXPECT_DOUBLE_EQ(c.tau, 113.0);  // from the uplink's arrival to the next update
    }
  }
  EXPECT_EQ(executed, 60);  // the one sent now arrives in 7 s
  EXPECT_LT(std::abs(deg(session.truth().state()(sim::kPivot) -
                         session.pivot_controller().IdealPivot(end, session.reference()))),
            1e-6);
}

}  // namespace
}  // namespace tiltops::control
