// The detectors on synthetic frames (pivot disagreement against the ground's own pulses,
// Earth-sensor plausibility), their limits and alarms, and the session raising them (and
// verifying its commands) on a clean run without a single false alarm.
#include "control/detection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/session.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

FrameRecord Frame(double t, double pivot_deg, double roll_meas = 0.0, double roll_est = 0.0, double pitch_meas = 0.0,
                  double pitch_est = 0.0) {
  FrameRecord r{};
  r[kChT] = t;
  r[kChPivot] = pivot_deg;
  r[kChRollMeas] = roll_meas;
  r[kChRollEst] = roll_est;
  r[kChPitchMeas] = pitch_meas;
  r[kChPitchEst] = pitch_est;
  return r;
}

class DetectionTest : public ::testing::Test {
 protected:
  sim::Scenario scenario = testing::KoreasatScenario();
};

TEST_F(DetectionTest, ExpectedPivotIntegratesTheCommandedPulses) {
  Detection d(scenario);
  d.OnFrame(Frame(0.0, 0.3), 0.0, 0.0);
  d.AddExpectedPulse({10.0, 20.0, rad(0.02)});
  d.AddExpectedPulse({120.0, 130.0, rad(0.02)});
  EXPECT_NEAR(d.ExpectedPivotDeg(15.0), 0.3 + 0.02 * 5.0, 1e-12);
  EXPECT_NEAR(d.ExpectedPivotDeg(60.0), 0.5, 1e-12);
  EXPECT_NEAR(d.ExpectedPivotDeg(200.0), 0.7, 1e-12);
  // The pivot doing what was commanded: no disagreement at any frame, before, during, after.
  for (double t = 2.0; t <= 300.0; t += 2.0) {
    const double truth = 0.3 + 0.02 * (std::clamp(t, 10.0, 20.0) - 10.0 + std::clamp(t, 120.0, 130.0) - 120.0);
    ASSERT_NEAR(d.OnFrame(Frame(t, truth), 0.0, 0.0).pivot_disagree_deg, 0.0, 1e-12) << t;
  }
  // Pulses over are folded into the sum: the expectation is unchanged afterwards.
  EXPECT_NEAR(d.ExpectedPivotDeg(1e6), 0.7, 1e-12);
}

TEST_F(DetectionTest, AStuckPivotDisagreesByWhatWasCommanded) {
  Detection d(scenario);
  d.OnFrame(Frame(0.0, 0.3), 0.0, 0.0);
  d.AddExpectedPulse({10.0, 20.0, rad(0.02)});
  d.AddExpectedPulse({120.0, 130.0, rad(0.02)});
  double last = 0.0;
  for (double t = 2.0; t <= 300.0; t += 2.0) last = d.OnFrame(Frame(t, 0.3), 0.0, 0.0).pivot_disagree_deg;
  EXPECT_NEAR(last, 2.0 * 0.02 * 10.0, 1e-12);  // 2·γ̇·τ of the pair
}

TEST_F(DetectionTest, ADriftingPivotCrossesTheYellowLimitAtLimitOverRate) {
  const Limits limits(scenario);
  const double yellow = limits.at(kLimPivotDisagree).yellow;
  const double rate = 1e-4;  // deg/s, nothing commanded
  Detection d(scenario);
  AlarmBoard board;
  double t_raised = -1.0;
  for (double t = 0.0; t <= 1000.0 && t_raised < 0.0; t += 2.0) {
    const DetectionValues v = d.OnFrame(Frame(t, 0.1 + rate * t), 0.0, 0.0);
    if (board.Evaluate(t, kLimPivotDisagree, v.pivot_disagree_deg, limits).kind == AlarmChange::Kind::kRaised) t_raised = t;
  }
  // The first frame beyond yellow: yellow/rate, rounded up to a frame.
  EXPECT_NEAR(t_raised, std::ceil(yellow / rate / 2.0 + 1e-9) * 2.0, 2.0);
  ASSERT_EQ(board.alarms().size(), 1u);
  EXPECT_EQ(board.alarms()[0].key, "pivot_disagree");
  EXPECT_EQ(board.alarms()[0].procedure, "pivot_anomaly");
  EXPECT_NE(board.alarms()[0].text.find("→ procedure pivot_anomaly"), std::string::npos) << board.alarms()[0].text;
}

TEST_F(DetectionTest, RealignTakesTheNextTelemeteredPivotAsExpected) {
  Detection d(scenario);
  d.OnFrame(Frame(0.0, 0.3), 0.0, 0.0);
  d.AddExpectedPulse({10.0, 20.0, rad(0.02)});
  EXPECT_NEAR(d.OnFrame(Frame(30.0, 0.3), 0.0, 0.0).pivot_disagree_deg, 0.2, 1e-12);
  d.RealignPivot();
  EXPECT_NEAR(d.OnFrame(Frame(32.0, 0.3), 0.0, 0.0).pivot_disagree_deg, 0.0, 1e-12);
  // Commands after the realignment count from the new anchor.
  d.AddExpectedPulse({40.0, 45.0, rad(-0.02)});
  EXPECT_NEAR(d.ExpectedPivotDeg(50.0), 0.2, 1e-12);
}

TEST_F(DetectionTest, EarthSensorJumpIsTheMeanInnovationOverFifteenFrames) {
  Detection d(scenario);
  for (int k = 0; k < kInnovationFrames - 1; ++k) {
    EXPECT_TRUE(std::isnan(d.OnFrame(Frame(2.0 * k, 0.0), rad(0.01), 0.0).es_jump_deg)) << k;  // window not full
  }
  EXPECT_NEAR(d.OnFrame(Frame(28.0, 0.0), rad(0.01), 0.0).es_jump_deg, 0.01, 1e-12);
  // A pitch step of 0.3 deg in one frame: 0.3/15 of it in the mean at once.
  EXPECT_NEAR(d.OnFrame(Frame(30.0, 0.0), rad(0.01), rad(-0.3)).es_jump_deg, 0.02, 1e-12);
  // A frame without Earth-sensor data (a dropout, the mask) restarts the window.
  EXPECT_TRUE(std::isnan(d.OnFrame(Frame(32.0, 0.0), NAN, NAN).es_jump_deg));
  EXPECT_TRUE(std::isnan(d.OnFrame(Frame(34.0, 0.0), 0.0, 0.0).es_jump_deg));
}

TEST_F(DetectionTest, WhiteInnovationsOfTheScenarioNoiseNeverReachTheDefaultYellow) {
  // 200 000 frames (4.6 days) of white innovations of the filter's R: the default yellow
  // is 6 σ of the 15-frame mean.
  const double sigma = std::sqrt(scenario.estimator.R_diag[1]);
  const double yellow = Limits(scenario).at(kLimEarthSensorJump).yellow;
  EXPECT_NEAR(yellow, 6.0 * deg(sigma) / std::sqrt(15.0), 1e-12);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, sigma);
  Detection d(scenario);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double v = d.OnFrame(Frame(2.0 * k, 0.0), n(rng), n(rng)).es_jump_deg;
    if (std::isfinite(v)) worst = std::max(worst, v);
  }
  EXPECT_LT(worst, yellow);
  EXPECT_GT(worst, 0.5 * yellow);  // the noise is there: the test can fail
  // A bias of 2.5 σ (0.04 deg for KOREASAT) is found within one window (30 s).
  Detection b(scenario);
  double last = 0.0;
  for (int k = 0; k < 15; ++k) last = b.OnFrame(Frame(2.0 * k, 0.0), n(rng) + 2.5 * sigma, n(rng)).es_jump_deg;
  EXPECT_GT(last, yellow);
}

TEST_F(DetectionTest, ThresholdsComeFromTheScenarioLimits) {
  scenario.limits.push_back({"pivot_disagree", 0.02, 0.2});
  scenario.limits.push_back({"es_jump", 0.5, 1.0});
  const Limits limits(scenario);
  EXPECT_DOUBLE_EQ(limits.at(kLimPivotDisagree).yellow, 0.02);
  EXPECT_DOUBLE_EQ(limits.at(kLimPivotDisagree).red, 0.2);
  EXPECT_DOUBLE_EQ(limits.at(kLimEarthSensorJump).yellow, 0.5);
  sim::Scenario bad = testing::KoreasatScenario();
  bad.limits.push_back({"pivot_disagree", 0.2, 0.1});
  EXPECT_THROW((void)Limits(bad), std::invalid_argument);
}

TEST_F(DetectionTest, TelemetryGapAndNisAlarmsNameTheirProcedures) {
  const Limits limits(scenario);
  AlarmBoard board;
  board.Evaluate(10.0, kLimTlmAge, 100.0, limits);
  board.Evaluate(10.0, kLimNis, 50.0, limits);
  ASSERT_EQ(board.alarms().size(), 2u);
  EXPECT_EQ(board.alarms()[0].procedure, "telemetry_gap");
  EXPECT_EQ(board.alarms()[1].procedure, "sensor_intrusion");
}

// A clean 6-hour run: every pivot pair and torquer command verified, none failed, and not
// one detection alarm (the detectors' false-alarm rate on the scenario's own noise).
TEST(SessionDetection, CleanRunVerifiesEveryCommandWithoutADetectionAlarm) {
  sim::Scenario sc = testing::KoreasatScenario();
  sc.tolerances.settle_s = 3 * 3600.0;  // the Earth-sensor detector is watched from here on
  Session s(sc);
  ASSERT_TRUE(s.AdvanceTo(6 * 3600.0).ok());
  int pairs = 0, torquer = 0;
  for (const Command& c : s.queue().retained()) {
    if (c.state != CommandState::kExecuted) continue;
    if (c.kind == CommandKind::kPivotPair && c.t_executed < 6 * 3600.0 - 600.0) {
      ++pairs;
      EXPECT_EQ(c.verification, VerificationState::kVerified) << "#" << c.id << " " << c.verification_reason;
    }
    if (c.kind == CommandKind::kTorquer && c.t_executed < 6 * 3600.0 - 10.0) {
      ++torquer;
      EXPECT_NE(c.verification, VerificationState::kFailed) << "#" << c.id << " " << c.verification_reason;
    }
  }
  EXPECT_GT(pairs, 0);
  const std::array<int, 4> n = s.VerificationCounts();
  EXPECT_EQ(n[3], 0);
  EXPECT_GT(n[2], pairs - 1);
  for (const auto& [key, count] : s.alarm_board().counts()) {
    EXPECT_NE(key, "pivot_disagree");
    EXPECT_NE(key, "earth_sensor_jump");
    EXPECT_EQ(key.rfind("command_unverified", 0), std::string::npos) << key;
  }
  (void)torquer;
}

// The filter's Earth-sensor mask: h-only updates, so the attitude uncertainty grows over
// the window and falls back once the sensor is used again.
TEST(SessionDetection, MaskedEarthSensorLetsTheAttitudeUncertaintyGrow) {
  Session s(testing::KoreasatScenario());
  ASSERT_TRUE(s.AdvanceTo(3600.0).ok());
  const double sigma_before = s.ekf().sigma(sim::kRoll);
  s.MaskEarthSensor(3600.0, 5400.0, "test");
  ASSERT_TRUE(s.AdvanceTo(5398.0).ok());
  const double sigma_masked = s.ekf().sigma(sim::kRoll);
  EXPECT_GT(sigma_masked, 1.3 * sigma_before);  // measured 1.58x over 30 min
  EXPECT_TRUE(s.ekf().EarthSensorMasked(5000.0));
  EXPECT_FALSE(s.ekf().EarthSensorMasked(5400.0));
  ASSERT_TRUE(s.AdvanceTo(9000.0).ok());
  EXPECT_LT(s.ekf().sigma(sim::kRoll), 0.5 * sigma_masked);
  EXPECT_THROW(s.MaskEarthSensor(10.0, 5.0, "test"), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::control
