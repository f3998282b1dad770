// Alarms and the limits behind them: raised at yellow and again at red, with the onset and
// the current value; raised again every time the condition comes back (never latched);
// acknowledged; counted. And the session raising them from its own record.
#include "control/alarms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "service/service.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

class AlarmsTest : public ::testing::Test {
 protected:
  sim::Scenario scenario = testing::KoreasatScenario();
  Limits limits{scenario};
  AlarmBoard board;
};

TEST_F(AlarmsTest, DefaultsFollowTheScenario) {
  EXPECT_NEAR(limits.at(kLimPivot).yellow, 0.9 * deg(scenario.spacecraft.pivot_max_rad), 1e-12);
  EXPECT_NEAR(limits.at(kLimYawErr).yellow, deg(scenario.tolerances.yaw_max_rad), 1e-12);
  EXPECT_NEAR(limits.at(kLimYawErr).red, 2.0 * deg(scenario.tolerances.yaw_max_rad), 1e-12);
  EXPECT_DOUBLE_EQ(limits.at(kLimNis).yellow, 12.0);
  EXPECT_DOUBLE_EQ(limits.at(kLimTlmAge).yellow, 3.0 * scenario.sensors.telemetry_period_s);
  EXPECT_DOUBLE_EQ(limits.settle_s(), scenario.tolerances.settle_s);
}

TEST_F(AlarmsTest, RaisedAtYellowAgainAtRedWithOnsetAndCurrentValue) {
  limits.Set(kLimYawErr, AlarmLevel::kYellow, 0.3);
  limits.Set(kLimYawErr, AlarmLevel::kRed, 0.4);
  EXPECT_EQ(board.Evaluate(0.0, kLimYawErr, 0.1, limits).kind, AlarmChange::Kind::kNone);
  EXPECT_TRUE(board.alarms().empty());
  const AlarmChange y = board.Evaluate(2.0, kLimYawErr, 0.35, limits);
  EXPECT_EQ(y.kind, AlarmChange::Kind::kRaised);
  EXPECT_EQ(y.text, "yaw estimate − reference +0.350 deg beyond yellow 0.300 deg");
  ASSERT_EQ(board.alarms().size(), 1u);
  EXPECT_EQ(board.alarms()[0].key, "yaw_err");
  EXPECT_EQ(board.Evaluate(4.0, kLimYawErr, 0.38, limits).kind, AlarmChange::Kind::kNone);
  EXPECT_DOUBLE_EQ(board.alarms()[0].onset_value, 0.35);
  EXPECT_DOUBLE_EQ(board.alarms()[0].value, 0.38);
  board.Acknowledge();
  EXPECT_EQ(board.unacknowledged(), 0);
  // Yellow → red: raised again, to acknowledge again.
  EXPECT_EQ(board.Evaluate(6.0, kLimYawErr, 0.45, limits).kind, AlarmChange::Kind::kRaised);
  const Alarm& a = board.alarms()[0];
  EXPECT_EQ(a.level, AlarmLevel::kRed);
  EXPECT_DOUBLE_EQ(a.onset_value, 0.45);
  EXPECT_DOUBLE_EQ(a.limit, 0.4);
  EXPECT_DOUBLE_EQ(a.t_raised, 6.0);
  EXPECT_FALSE(a.acknowledged);
  EXPECT_EQ(board.counts().at("yaw_err").raised, 2);
  EXPECT_EQ(board.counts().at("yaw_err").red, 1);
}

TEST_F(AlarmsTest, AnAlarmThatClearsAndComesBackIsRaisedAgainAndCounted) {
  // Unacknowledged: the old board set it active again silently (one latched alarm hid
  // every later violation).
  int raised = 0, cleared = 0;
  for (int k = 0; k < 5; ++k) {
    raised += board.Evaluate(10.0 * k, kLimNis, 20.0, limits).kind == AlarmChange::Kind::kRaised;
    cleared += board.Evaluate(10.0 * k + 5, kLimNis, 3.0, limits).kind == AlarmChange::Kind::kCleared;
  }
  EXPECT_EQ(raised, 5);
  EXPECT_EQ(cleared, 5);
  EXPECT_EQ(board.counts().at("ekf_divergence").raised, 5);
  EXPECT_EQ(board.raised_total(), 5);
  ASSERT_EQ(board.alarms().size(), 1u);  // one entry, raised five times
  EXPECT_EQ(board.alarms()[0].raised, 5);
  EXPECT_EQ(board.Acknowledge(), 1);
  EXPECT_TRUE(board.alarms().empty());  // acknowledged and cleared: gone
  EXPECT_EQ(board.Evaluate(60.0, kLimNis, 40.0, limits).kind, AlarmChange::Kind::kRaised);
  EXPECT_EQ(board.alarms()[0].level, AlarmLevel::kRed);
}

TEST_F(AlarmsTest, HysteresisKeepsNoiseOnALimitFromChattering) {
  limits.Set(kLimNis, AlarmLevel::kYellow, 10.0);
  int raised = 0;
  for (int k = 0; k < 100; ++k) {
    raised += board.Evaluate(k, kLimNis, k % 2 ? 10.2 : 9.8, limits).kind == AlarmChange::Kind::kRaised;
  }
  EXPECT_EQ(raised, 1);  // 9.8 is not back by 10 % of the limit
  EXPECT_EQ(board.Evaluate(100, kLimNis, 8.9, limits).kind, AlarmChange::Kind::kCleared);
}

TEST_F(AlarmsTest, BelowLimitsAlarmWhenTheValueFalls) {
  // The schedule: yellow when it has run dry, red after 10 min dry.
  EXPECT_EQ(board.Evaluate(0, kLimSchedule, 1200.0, limits).kind, AlarmChange::Kind::kNone);
  const AlarmChange y = board.Evaluate(1, kLimSchedule, -10.0, limits);
  EXPECT_EQ(y.kind, AlarmChange::Kind::kRaised);
  EXPECT_EQ(board.alarms()[0].level, AlarmLevel::kYellow);
  EXPECT_EQ(board.Evaluate(2, kLimSchedule, -700.0, limits).kind, AlarmChange::Kind::kRaised);
  EXPECT_EQ(board.alarms()[0].text, "pivot schedule dry for 12 min, 0 upcoming (red)");
  limits.Set(kLimSchedule, AlarmLevel::kYellow, 900.0);
  EXPECT_EQ(AlarmText(kLimSchedule, AlarmLevel::kYellow, 600.0, 900.0), "pivot schedule runs dry in 10 min (yellow)");
}

TEST_F(AlarmsTest, SetRefusesRedInsideYellowAndNegativeMagnitudes) {
  limits.Set(kLimYawErr, AlarmLevel::kYellow, 0.3);
  EXPECT_THROW(limits.Set(kLimYawErr, AlarmLevel::kRed, 0.2), std::invalid_argument);
  EXPECT_THROW(limits.Set(kLimYawErr, AlarmLevel::kRed, -1.0), std::invalid_argument);
  EXPECT_THROW(limits.Set(kLimYawErr, AlarmLevel::kRed, INFINITY), std::invalid_argument);
  EXPECT_THROW(limits.Set(kLimSchedule, AlarmLevel::kRed, 60.0), std::invalid_argument);  // below: red ≤ yellow
  limits.Set(kLimYawErr, AlarmLevel::kRed, NAN);  // off
  EXPECT_EQ(limits.Classify(kLimYawErr, 5.0, AlarmLevel::kNone), AlarmLevel::kYellow);
  try {
    limits.Set(kLimYawErr, AlarmLevel::kYellow, -0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "limit yaw_err yellow must be >= 0 (it bounds |yaw estimate − reference|), got -0.1");
  }
}

TEST_F(AlarmsTest, ScenarioLimitsOverrideTheDefaults) {
  scenario.limits.push_back({"yaw_err", 0.2, 0.25});
  scenario.limits.push_back({"pivot", std::nullopt, NAN});
  const Limits l(scenario);
  EXPECT_DOUBLE_EQ(l.at(kLimYawErr).yellow, 0.2);
  EXPECT_DOUBLE_EQ(l.at(kLimYawErr).red, 0.25);
  EXPECT_TRUE(std::isnan(l.at(kLimPivot).red));
  scenario.limits = {{"yaw_error", 0.2, std::nullopt}};
  EXPECT_THROW(Limits{scenario}, std::invalid_argument);
  EXPECT_EQ(FindLimit("tlm_age"), kLimTlmAge);
  EXPECT_FALSE(FindLimit("nope"));
}

// The session raises the telemetry-age alarm between frames when telemetry is slow.
TEST(SessionAlarms, TelemetryAgeIsWatchedBetweenFrames) {
  sim::Scenario s = testing::KoreasatScenario();
  s.sensors.telemetry_period_s = 64.0;
  s.limits.push_back({"tlm_age", 40.0, 60.0});
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(600.0).ok());
  const auto& counts = session.alarm_board().counts();
  ASSERT_TRUE(counts.count("tlm_age"));
  // Each 64-s gap passes 48 s (a 16-s ground-loop check) before the next frame clears it.
  EXPECT_GE(counts.at("tlm_age").raised, 8);
  EXPECT_EQ(counts.at("tlm_age").red, 0);
}

TEST(SessionAlarms, LimitsChangeLive) {
  sim::Scenario s = testing::KoreasatScenario();
  s.tolerances.settle_s = 0.0;
  s.limits.push_back({"roll_err", 5.0, 10.0});
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(60.0).ok());
  // The acquisition's roll error (0.5° initial) is far beyond a 0.01° yellow.
  auto is_roll = [](const Alarm& a) { return a.key == "roll_err"; };
  EXPECT_TRUE(std::none_of(session.alarms().begin(), session.alarms().end(), is_roll));
  session.SetLimit(kLimRollErr, AlarmLevel::kYellow, 0.01, "operator");
  EXPECT_THROW(session.SetLimit(kLimRollErr, AlarmLevel::kRed, 0.005, "operator"), std::invalid_argument);
  ASSERT_TRUE(session.AdvanceTo(64.0).ok());
  const auto roll = std::find_if(session.alarms().begin(), session.alarms().end(), is_roll);
  ASSERT_NE(roll, session.alarms().end());
  EXPECT_GT(roll->onset_value, 0.01);
  EXPECT_GT(roll->t_raised, 60.0);
}

// Issue 14: the service limits' defaults follow the scenario's service tolerances; the beam's
// is the miss that costs eirp_loss_max_dB by S.672's main lobe at the sub-satellite point.
TEST_F(AlarmsTest, ServiceLimitDefaultsFollowTheTolerancesAndTheBeamwidth) {
  const sim::Tolerances& tol = scenario.tolerances;
  EXPECT_DOUBLE_EQ(limits.at(kLimEirpLoss).yellow, tol.eirp_loss_max_dB);
  EXPECT_DOUBLE_EQ(limits.at(kLimEirpLoss).red, 2.0 * tol.eirp_loss_max_dB);
  EXPECT_NEAR(limits.at(kLimPolErr).yellow, deg(tol.pol_error_max_rad), 1e-12);
  EXPECT_NEAR(limits.at(kLimPolErr).red, 2.0 * deg(tol.pol_error_max_rad), 1e-12);
  // Independently: off-axis angle θ with 12 (θ/θ3dB)² = L, seen from the orbit's altitude.
  const double theta = scenario.service.beamwidth_3dB_rad * std::sqrt(tol.eirp_loss_max_dB / 12.0);
  const double yellow_km = (scenario.orbit.elements.a_m - 6378137.0) * std::tan(theta) / 1000.0;
  EXPECT_NEAR(limits.at(kLimBeamErr).yellow, yellow_km, 1e-9);
  EXPECT_NEAR(limits.at(kLimBeamErr).red, 2.0 * yellow_km, 1e-9);
  // 3° beam, 1 dB, GEO: about 541 km (a loss of 1 dB at 0.866° off axis).
  if (std::abs(deg(scenario.service.beamwidth_3dB_rad) - 3.0) < 1e-12 && tol.eirp_loss_max_dB == 1.0) {
    EXPECT_NEAR(limits.at(kLimBeamErr).yellow, 541.0, 2.0);
  }
  // S.672 at that angle gives the tolerance back.
  EXPECT_NEAR(service::S672LossDb(theta, scenario.service.beamwidth_3dB_rad), tol.eirp_loss_max_dB, 1e-9);
  EXPECT_EQ(FindLimit("beam_err"), kLimBeamErr);
  EXPECT_EQ(FindLimit("eirp_loss"), kLimEirpLoss);
  EXPECT_EQ(FindLimit("pol_err"), kLimPolErr);
  scenario.tolerances.eirp_loss_max_dB = 0.0;  // no basis: both off
  const Limits off(scenario);
  EXPECT_TRUE(std::isnan(off.at(kLimBeamErr).yellow));
  EXPECT_TRUE(std::isnan(off.at(kLimEirpLoss).yellow));
  scenario.limits = {{"eirp_loss", 0.5, 0.4}};
  EXPECT_THROW(Limits{scenario}, std::invalid_argument);  // red inside yellow
  scenario.limits = {{"beam_err", -1.0, std::nullopt}};
  EXPECT_THROW(Limits{scenario}, std::invalid_argument);
}

TEST_F(AlarmsTest, ServiceAlarmTexts) {
  limits.Set(kLimEirpLoss, AlarmLevel::kRed, NAN);
  limits.Set(kLimEirpLoss, AlarmLevel::kYellow, 0.5);
  const AlarmChange c = board.Evaluate(10.0, kLimEirpLoss, 0.75, limits);
  EXPECT_EQ(c.kind, AlarmChange::Kind::kRaised);
  EXPECT_EQ(c.text, "EIRP loss 0.75 dB at the target (yellow beyond 0.50 dB)");
  EXPECT_EQ(board.alarms()[0].key, "eirp_loss");
}

// The session watches the estimate's service channels, only after settle_s, and live limits apply.
TEST(SessionAlarms, ServiceLimitsOnTheEstimateAfterSettling) {
  sim::Scenario s = testing::KoreasatScenario();
  s.tolerances.settle_s = 120.0;
  s.limits.push_back({"eirp_loss", 1e-6, 1.0});
  s.limits.push_back({"beam_err", 0.001, std::nullopt});
  s.limits.push_back({"pol_err", 1e-6, std::nullopt});
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(110.0).ok());
  auto find = [&](std::string_view key) {
    return std::find_if(session.alarms().begin(), session.alarms().end(), [&](const Alarm& a) { return a.key == key; });
  };
  EXPECT_EQ(find("eirp_loss"), session.alarms().end()) << "watched before settle_s";
  ASSERT_TRUE(session.AdvanceTo(130.0).ok());
  for (std::string_view key : {"eirp_loss", "beam_err", "pol_err"}) {
    const auto a = find(key);
    ASSERT_NE(a, session.alarms().end()) << key;
    EXPECT_GE(a->t_raised, 120.0) << key;
  }
  // The current value is the estimate's, not the truth's.
  EXPECT_DOUBLE_EQ(find("eirp_loss")->value, session.service().estimate().eirp_loss_dB);
  EXPECT_DOUBLE_EQ(find("beam_err")->value, session.service().estimate().beam_error_km);
  // Live: a yellow far above the value clears it (after the hysteresis margin).
  session.SetLimit(kLimBeamErr, AlarmLevel::kRed, NAN, "operator");
  session.SetLimit(kLimBeamErr, AlarmLevel::kYellow, 1e6, "operator");
  ASSERT_TRUE(session.AdvanceTo(140.0).ok());
  EXPECT_FALSE(find("beam_err")->active);
}

}  // namespace
}  // namespace tiltops::control
