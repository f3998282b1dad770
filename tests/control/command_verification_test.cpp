// Command verification against synthetic telemetry: each kind verified when its expected
// effect shows inside its window, failed with the reason when it does not, never decided
// before the window opens; superseded checks end without a verdict.
#include "control/command_verification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

FrameRecord Frame(double t, double pivot_deg = 0.0, double torquer = 0.0, double pitch_est_deg = 0.0) {
  FrameRecord r{};
  r[kChT] = t;
  r[kChPivot] = pivot_deg;
  r[kChTorquer] = torquer;
  r[kChPitchEst] = pitch_est_deg;
  return r;
}

class VerificationTest : public ::testing::Test {
 protected:
  VerificationTest() {
    p.pivot_rate_max_rad_s = rad(0.05);
    p.pivot_window_s = 20.0;
    p.torquer_window_s = 6.0;
    p.pitch_settle_s = 40.0;
    p.pitch_window_s = 60.0;
    p.pitch_tol_deg = 0.02;
    p.pitch_from_s = 0.0;
  }
  static Command Pair(int id, double rate_deg_s, double tau = 10.0, double gap = 110.0) {
    Command c;
    c.id = id;
    c.kind = CommandKind::kPivotPair;
    c.rate = rad(rate_deg_s);
    c.tau = tau;
    c.gap = gap;
    return c;
  }
  // Runs frames every 2 s from t0 to t1 with pivot(t), stopping at the first verdict.
  VerificationOutcome RunUntilVerdict(CommandVerifier& v, double t0, double t1, double (*pivot)(double)) {
    for (double t = t0; t <= t1; t += 2.0) {
      const auto out = v.OnFrame(Frame(t, pivot(t)));
      if (!out.empty()) return out.front();
    }
    return {};
  }
  VerificationParams p;
};

// Truth of a +0.01 deg/s pair of 10 s pulses executed at t = 100 s, gap 110 s, from 0.5 deg.
double PairPivot(double t) {
  auto on = [](double a, double b, double t_) { return std::clamp(t_, a, b) - a; };
  return 0.5 + 0.01 * (on(100.0, 110.0, t) + on(210.0, 220.0, t));
}
double StuckPivot(double) { return 0.5; }
double HalfPivot(double t) { return t < 210.0 ? PairPivot(t) : 0.6; }

TEST_F(VerificationTest, PivotPairVerifiedWhenTheTelemeteredPivotMovedByTwoRateTau) {
  CommandVerifier v(p);
  EXPECT_EQ(v.Start(Pair(7, 0.01), 100.0, {rad(0.5), 0.0, 0.0}, nullptr), VerificationState::kPending);
  // Nothing is decided before both pulses are over (t = 100 + 110 + 10 s).
  for (double t = 102.0; t < 220.0; t += 2.0) ASSERT_TRUE(v.OnFrame(Frame(t, PairPivot(t))).empty()) << t;
  const auto out = v.OnFrame(Frame(220.0, PairPivot(220.0)));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].command_id, 7);
  EXPECT_EQ(out[0].state, VerificationState::kVerified);
  EXPECT_DOUBLE_EQ(out[0].t_s, 220.0);
  EXPECT_NE(out[0].reason.find("moved +0.2000 deg"), std::string::npos) << out[0].reason;
  EXPECT_NE(out[0].reason.find("commanded +0.2000"), std::string::npos) << out[0].reason;
  EXPECT_EQ(v.pending(), 0u);
}

TEST_F(VerificationTest, PivotPairFailsWhenThePivotIsStuck) {
  CommandVerifier v(p);
  v.Start(Pair(3, 0.01), 100.0, {rad(0.5), 0.0, 0.0}, nullptr);
  const VerificationOutcome o = RunUntilVerdict(v, 102.0, 400.0, StuckPivot);
  EXPECT_EQ(o.state, VerificationState::kFailed);
  // The window closes pivot_window_s after the motion should be over: 220 + 20 s.
  EXPECT_DOUBLE_EQ(o.t_s, 240.0);
  EXPECT_NE(o.reason.find("moved +0.0000 deg in 140 s, commanded +0.2000 ± 0.0200 deg"), std::string::npos) << o.reason;
}

TEST_F(VerificationTest, PivotPairFailsWhenOnlyOnePulseRan) {
  CommandVerifier v(p);
  v.Start(Pair(4, 0.01), 100.0, {rad(0.5), 0.0, 0.0}, nullptr);
  const VerificationOutcome o = RunUntilVerdict(v, 102.0, 400.0, HalfPivot);
  EXPECT_EQ(o.state, VerificationState::kFailed);
  EXPECT_NE(o.reason.find("moved +0.1000 deg"), std::string::npos) << o.reason;
}

TEST_F(VerificationTest, PivotStepJudgedAfterItsDurationAtTheRateLimit) {
  CommandVerifier v(p);
  Command c;
  c.id = 9;
  c.kind = CommandKind::kPivotStep;
  c.value = rad(-0.1);  // 2 s at 0.05 deg/s
  v.Start(c, 50.0, {0.0, 0.0, 0.0}, nullptr);
  EXPECT_TRUE(v.OnFrame(Frame(50.0, 0.0)).empty());
  const auto out = v.OnFrame(Frame(52.0, -0.1));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, VerificationState::kVerified);
}

TEST_F(VerificationTest, TorquerVerifiedByTheCurrentFlagAfterExecutionOnly) {
  CommandVerifier v(p);
  Command c;
  c.id = 11;
  c.kind = CommandKind::kTorquer;
  c.polarity = -1;
  v.Start(c, 100.0, {}, nullptr);
  // A frame at the execution instant was taken before the command: it does not count.
  EXPECT_TRUE(v.OnFrame(Frame(100.0, 0.0, -1.0)).empty());
  const auto out = v.OnFrame(Frame(102.0, 0.0, -1.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, VerificationState::kVerified);
  EXPECT_NE(out[0].reason.find("flag -1"), std::string::npos) << out[0].reason;
}

TEST_F(VerificationTest, TorquerFailsWhenTheFlagNeverShowsThePolarity) {
  CommandVerifier v(p);
  Command c;
  c.id = 12;
  c.kind = CommandKind::kTorquer;
  c.polarity = 1;
  v.Start(c, 100.0, {}, nullptr);
  EXPECT_TRUE(v.OnFrame(Frame(102.0, 0.0, 0.0)).empty());
  EXPECT_TRUE(v.OnFrame(Frame(104.0, 0.0, 0.0)).empty());
  const auto out = v.OnFrame(Frame(106.0, 0.0, 0.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, VerificationState::kFailed);
  EXPECT_NE(out[0].reason.find("flag +0 6 s after execution, commanded +1"), std::string::npos) << out[0].reason;
}

TEST_F(VerificationTest, ANewerTorquerCommandSupersedesAPendingOne) {
  CommandVerifier v(p);
  Command a, b;
  a.id = 1;
  a.kind = b.kind = CommandKind::kTorquer;
  a.polarity = 1;
  b.id = 2;
  b.polarity = 0;
  v.Start(a, 100.0, {}, nullptr);
  std::vector<VerificationOutcome> superseded;
  v.Start(b, 101.0, {}, &superseded);
  ASSERT_EQ(superseded.size(), 1u);
  EXPECT_EQ(superseded[0].command_id, 1);
  EXPECT_EQ(superseded[0].state, VerificationState::kNone);
  EXPECT_NE(superseded[0].reason.find("superseded by #2"), std::string::npos);
  EXPECT_EQ(v.pending(), 1u);
}

TEST_F(VerificationTest, PitchReferenceFollowedWithinToleranceAfterSettling) {
  CommandVerifier v(p);
  Command c;
  c.id = 20;
  c.kind = CommandKind::kPitchReference;
  const double ref = 0.3, rate = 0.001;  // deg, deg/s
  v.Start(c, 1000.0, {0.0, rad(ref), rad(rate)}, nullptr);
  // Still settling: even a far-off estimate decides nothing.
  EXPECT_TRUE(v.OnFrame(Frame(1038.0, 0.0, 0.0, -1.0)).empty());
  const double t = 1040.0;
  const auto out = v.OnFrame(Frame(t, 0.0, 0.0, ref + rate * (t - 1000.0) + 0.01));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, VerificationState::kVerified);
}

TEST_F(VerificationTest, PitchReferenceFailsWhenThePitchDoesNotFollow) {
  CommandVerifier v(p);
  Command c;
  c.id = 21;
  c.kind = CommandKind::kPitchBias;
  v.Start(c, 1000.0, {0.0, rad(0.2), 0.0}, nullptr);
  VerificationOutcome o;
  for (double t = 1002.0; t <= 1200.0 && o.state == VerificationState::kNone; t += 2.0) {
    const auto out = v.OnFrame(Frame(t, 0.0, 0.0, 0.0));  // pitch stays at 0
    if (!out.empty()) o = out.front();
  }
  EXPECT_EQ(o.state, VerificationState::kFailed);
  EXPECT_DOUBLE_EQ(o.t_s, 1100.0);  // 40 s settling + 60 s window
  EXPECT_NE(o.reason.find("-0.2000 deg off"), std::string::npos) << o.reason;
}

TEST_F(VerificationTest, PitchCommandsBeforeTheRunSettledAreNotChecked) {
  p.pitch_from_s = 5000.0;
  CommandVerifier v(p);
  Command c;
  c.kind = CommandKind::kPitchReference;
  EXPECT_EQ(v.Start(c, 1000.0, {}, nullptr), VerificationState::kNone);
  EXPECT_EQ(v.pending(), 0u);
}

TEST(VerificationDefaults, ScaleWithTheScenario) {
  const sim::Scenario s = testing::KoreasatScenario();
  const VerificationParams p = DefaultVerificationParams(s);
  EXPECT_DOUBLE_EQ(p.pivot_window_s, 10.0 * s.sensors.telemetry_period_s);
  EXPECT_DOUBLE_EQ(p.torquer_window_s, 3.0 * s.sensors.telemetry_period_s);
  EXPECT_DOUBLE_EQ(p.pitch_from_s, s.tolerances.settle_s);
  EXPECT_GE(p.pitch_tol_deg, 6.0 * deg(std::sqrt(s.sensors.earth_sensor_noise_var_rad2)) - 1e-15);
}

}  // namespace
}  // namespace tiltops::control
