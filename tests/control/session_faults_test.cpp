// Faults through a whole session (issue 11): for every kind, a headless run with the fault
// scheduled completes, and the fault's truth effect shows in what the ground receives
// (the telemetry history), compared with a twin run without it. The ground never sees the
// fault itself: it is not in the operator's event log.
#include "control/session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "sim/faults.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

constexpr double kOnset = 1800.0, kLength = 1800.0, kEnd = 4000.0;

sim::Scenario Base() {
  sim::Scenario s = testing::KoreasatScenario();
  s.initial.roll_rad = s.initial.yaw_rad = s.initial.pitch_rad = 0.0;
  return s;
}

sim::FaultSpec Spec(sim::FaultKind kind, double value = 0.0) {
  sim::FaultSpec f;
  f.kind = kind;
  f.at_s = kOnset;
  f.duration_s = kLength;
  f.value = value;
  return f;
}

bool InWindow(double t) { return t >= kOnset && t < kOnset + kLength; }

// Runs `s` to kEnd (with `setup` applied to the session at the start) and returns it.
std::unique_ptr<Session> RunFor(const sim::Scenario& s, const std::function<void(Session&)>& setup = {}) {
  auto session = std::make_unique<Session>(s);
  if (setup) setup(*session);
  const AdvanceResult r = session->AdvanceTo(kEnd);
  EXPECT_TRUE(r.ok()) << r.message;
  return session;
}

// Every retained frame, for a predicate on (faulty, plain) frames at the same instant.
template <typename F>
int ForFrames(const Session& a, const Session& b, F f) {
  int n = 0;
  for (size_t i = a.history().LowerBound(0.0); i < a.history().size(); ++i) {
    if (!a.history().retained(i)) continue;
    const FrameRecord& ra = a.history()[i];
    const size_t j = b.history().LowerBound(ra[kChT]);
    if (j >= b.history().size() || b.history()[j][kChT] != ra[kChT]) continue;
    f(ra, b.history()[j]);
    ++n;
  }
  return n;
}

void ExpectFaultHiddenFromOperator(const Session& s) {
  for (const Event& e : s.events().retained()) {
    EXPECT_EQ(e.text.find("fault"), std::string::npos) << "the operator's log shows: " << e.text;
  }
  ASSERT_FALSE(s.faults().empty());
  EXPECT_FALSE(s.fault_events().empty());
}

TEST(SessionFaults, EarthSensorBiasShiftsTheTelemeteredRoll) {
  sim::Scenario s = Base();
  sim::FaultSpec f = Spec(sim::FaultKind::kEarthSensorBias, rad(0.1));
  f.axis = sim::FaultAxis::kRoll;
  sim::Scenario faulty = s;
  faulty.faults = {f};
  auto a = RunFor(faulty), b = RunFor(s);
  // The noise draws are the same: measured minus true roll differs by the bias, in the window only.
  const int n = ForFrames(*a, *b, [](const FrameRecord& x, const FrameRecord& y) {
    const double shift = (x[kChRollMeas] - x[kChRoll]) - (y[kChRollMeas] - y[kChRoll]);
    EXPECT_NEAR(shift, InWindow(x[kChT]) ? 0.1 : 0.0, 1e-9) << x[kChT];
  });
  EXPECT_EQ(n, static_cast<int>(kEnd / 2.0) + 1);
  ExpectFaultHiddenFromOperator(*a);
}

TEST(SessionFaults, EarthSensorNoiseFactorMultipliesTheNoise) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kEarthSensorNoise, 4.0)};
  auto a = RunFor(faulty), b = RunFor(Base());
  ForFrames(*a, *b, [](const FrameRecord& x, const FrameRecord& y) {
    const double k = InWindow(x[kChT]) ? 4.0 : 1.0;
    EXPECT_NEAR(x[kChPitchMeas] - x[kChPitch], k * (y[kChPitchMeas] - y[kChPitch]), 1e-9) << x[kChT];
  });
}

TEST(SessionFaults, DropoutLeavesNoRollPitchAndTheFilterCoasts) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kEarthSensorDropout)};
  auto a = RunFor(faulty);
  int dropped = 0;
  for (size_t i = 0; i < a->history().size(); ++i) {
    const FrameRecord& r = a->history()[i];
    EXPECT_EQ(std::isnan(r[kChRollMeas]), InWindow(r[kChT])) << r[kChT];
    EXPECT_TRUE(std::isfinite(r[kChRollEst]) && std::isfinite(r[kChHMeas]));
    if (std::isnan(r[kChPitchMeas])) ++dropped;
  }
  EXPECT_EQ(dropped, static_cast<int>(kLength / 2.0));
  // Without the Earth sensor the roll uncertainty grows; it comes back once the sensor does.
  const FrameRecord& before = a->history()[a->history().LowerBound(kOnset - 2.0)];
  const FrameRecord& late = a->history()[a->history().LowerBound(kOnset + kLength - 2.0)];
  EXPECT_GT(late[kChRollSigma], 2.0 * before[kChRollSigma]);
  EXPECT_LT(a->history().latest()[kChRollSigma], late[kChRollSigma]);
}

TEST(SessionFaults, SunIntrusionSpikesAtThePredictedTimes) {
  sim::Scenario faulty = Base();
  sim::FaultSpec f = Spec(sim::FaultKind::kSensorIntrusion, rad(sim::kSunIntrusionPeak_deg));
  f.at_s = 0.0;
  f.duration_s = 0.0;  // all day
  f.body = sim::FaultBody::kSun;
  faulty.faults = {f};
  const sim::FaultModel model(faulty);
  double peak_t = 0.0, peak_w = 0.0;
  for (double t = 0.0; t < 86400.0; t += 2.0) {
    const double w = model.Intrusion(sim::FaultBody::kSun, t).weight;
    if (w > peak_w) peak_w = w, peak_t = t;
  }
  ASSERT_GT(peak_w, 0.9) << "the equinox Sun crosses the limb every night";
  Session a(faulty), b(Base());
  ASSERT_TRUE(a.AdvanceTo(peak_t).ok());
  ASSERT_TRUE(b.AdvanceTo(peak_t).ok());
  const FrameRecord& x = a.history().latest();
  const FrameRecord& y = b.history().latest();
  const double spike = std::hypot((x[kChRollMeas] - x[kChRoll]) - (y[kChRollMeas] - y[kChRoll]),
                                  (x[kChPitchMeas] - x[kChPitch]) - (y[kChPitchMeas] - y[kChPitch]));
  EXPECT_NEAR(spike, sim::kSunIntrusionPeak_deg * peak_w, 1e-6);
  // An hour before, no spike.
  const FrameRecord& x0 = a.history()[a.history().LowerBound(peak_t - 3600.0)];
  const FrameRecord& y0 = b.history()[b.history().LowerBound(peak_t - 3600.0)];
  EXPECT_NEAR(x0[kChRollMeas] - x0[kChRoll], y0[kChRollMeas] - y0[kChRoll], 1e-9);
}

TEST(SessionFaults, TelemetryGapStopsFramesAndRaisesTheAgeAlarm) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kTelemetryGap)};
  auto a = RunFor(faulty);
  for (size_t i = 0; i < a->history().size(); ++i) EXPECT_FALSE(InWindow(a->history()[i][kChT]));
  EXPECT_EQ(a->history().size(), static_cast<size_t>(kEnd / 2.0) + 1 - static_cast<size_t>(kLength / 2.0));
  EXPECT_EQ(a->link().frames_lost(), static_cast<long>(kLength / 2.0));
  bool age_alarm = false;
  for (const Alarm& al : a->alarms()) age_alarm = age_alarm || al.key == "tlm_age";
  EXPECT_TRUE(age_alarm);
}

TEST(SessionFaults, UplinkLossKeepsCommandsOffTheSpacecraft) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kUplinkLoss)};
  auto a = RunFor(faulty);
  EXPECT_GT(a->link().lost(), 0);
  // The ground's record has the pivot pairs of the window; the spacecraft never ran them.
  int pairs = 0;
  for (const Command& c : a->queue().retained()) {
    if (c.kind != CommandKind::kPivotPair || c.state != CommandState::kExecuted || !InWindow(c.t_executed)) continue;
    ++pairs;
    const double t = c.t_executed + 1.0;
    EXPECT_EQ(a->link().commanded().At(t).pivot_rate, c.rate);
    EXPECT_EQ(a->truth().timeline().At(t).pivot_rate, 0.0);
  }
  EXPECT_GE(pairs, 1);
  // And the telemetered pivot did not move during the window.
  const double p0 = a->history()[a->history().LowerBound(kOnset)][kChPivot];
  const double p1 = a->history()[a->history().LowerBound(kOnset + kLength - 2.0)][kChPivot];
  EXPECT_EQ(p0, p1);
}

TEST(SessionFaults, UplinkDelayStartsThePulsesLate) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kUplinkDelay, 30.0)};
  auto a = RunFor(faulty);
  EXPECT_GT(a->link().delayed(), 0);
  int pairs = 0;
  for (const Command& c : a->queue().retained()) {
    if (c.kind != CommandKind::kPivotPair || c.state != CommandState::kExecuted || !InWindow(c.t_executed)) continue;
    ++pairs;
    EXPECT_EQ(a->truth().timeline().At(c.t_executed + 1.0).pivot_rate, 0.0);
    EXPECT_EQ(a->truth().timeline().At(c.t_executed + 31.0).pivot_rate, c.rate);
  }
  EXPECT_GE(pairs, 1);
}

TEST(SessionFaults, WheelTorqueFailureShowsInTheWheelTorque) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kWheelTorqueDegradation, 0.0)};
  auto a = RunFor(faulty);
  double outside = 0.0;
  for (size_t i = 0; i < a->history().size(); ++i) {
    const FrameRecord& r = a->history()[i];
    if (InWindow(r[kChT])) EXPECT_EQ(r[kChWheelTorque], 0.0) << r[kChT];
    else outside = std::max(outside, std::abs(r[kChWheelTorque]));
  }
  EXPECT_GT(outside, 0.0);
}

TEST(SessionFaults, PivotStuckHoldsTheTelemeteredPivot) {
  sim::Scenario faulty = Base();
  faulty.faults = {Spec(sim::FaultKind::kPivotStuck)};
  auto a = RunFor(faulty), b = RunFor(Base());
  const auto moved = [&](const Session& s) {
    return s.history()[s.history().LowerBound(kOnset + kLength - 2.0)][kChPivot] -
           s.history()[s.history().LowerBound(kOnset)][kChPivot];
  };
  EXPECT_EQ(moved(*a), 0.0);
  EXPECT_NE(moved(*b), 0.0);  // the pairs of the window move it when nothing is wrong
}

TEST(SessionFaults, PivotDriftMovesThePivotAtItsRate) {
  sim::Scenario s = Base();
  s.control.pivot.enabled = false;  // only the drift moves it
  sim::Scenario faulty = s;
  faulty.faults = {Spec(sim::FaultKind::kPivotDrift, rad(0.0005))};
  auto a = RunFor(faulty);
  const FrameRecord& end = a->history()[a->history().LowerBound(kOnset + kLength)];
  EXPECT_NEAR(end[kChPivot] - a->history()[a->history().LowerBound(kOnset)][kChPivot], 0.0005 * kLength, 1e-9);
}

// Torquer and field faults: twin runs with open-loop control (manual torquer, no pivot
// pairs) so that the truth depends only on what the torquer really does.
sim::Scenario OpenLoop() {
  sim::Scenario s = Base();
  s.control.pivot.enabled = false;
  s.control.torquer.enabled = false;
  return s;
}

void Torquer(Session& s, int polarity, double t_tag) {
  CommandRequest r;
  r.kind = CommandKind::kTorquer;
  r.polarity = polarity;
  r.t_tag = t_tag;
  ASSERT_TRUE(s.Submit(r).ok);
}

void ExpectSameRoll(const Session& a, const Session& b) {
  ForFrames(a, b, [](const FrameRecord& x, const FrameRecord& y) {
    EXPECT_NEAR(x[kChRollMeas], y[kChRollMeas], 1e-7) << x[kChT];
  });
}

TEST(SessionFaults, TorquerReversedActsLikeTheOppositeCommand) {
  sim::Scenario faulty = OpenLoop();
  faulty.faults = {Spec(sim::FaultKind::kTorquerReversed)};
  auto a = RunFor(faulty, [](Session& s) { Torquer(s, 1, kOnset); });
  auto b = RunFor(OpenLoop(), [](Session& s) { Torquer(s, -1, kOnset), Torquer(s, 1, kOnset + kLength); });
  ExpectSameRoll(*a, *b);
  EXPECT_EQ(a->history()[a->history().LowerBound(kOnset + 10.0)][kChTorquer], 1.0);  // the flag shows what was commanded
}

TEST(SessionFaults, TorquerFailedOffAndStuckOnShowInTheFlag) {
  sim::Scenario off = OpenLoop();
  off.faults = {Spec(sim::FaultKind::kTorquerFailedOff)};
  auto a = RunFor(off, [](Session& s) { Torquer(s, 1, 600.0); });
  auto b = RunFor(OpenLoop(), [](Session& s) { Torquer(s, 1, 600.0), Torquer(s, 0, kOnset), Torquer(s, 1, kOnset + kLength); });
  ExpectSameRoll(*a, *b);
  EXPECT_EQ(a->history()[a->history().LowerBound(kOnset + 10.0)][kChTorquer], 0.0);

  sim::Scenario stuck = OpenLoop();
  stuck.faults = {Spec(sim::FaultKind::kTorquerStuckOn)};
  auto c = RunFor(stuck, [](Session& s) { Torquer(s, -1, 600.0), Torquer(s, 0, kOnset + 600.0); });
  auto d = RunFor(OpenLoop(), [](Session& s) { Torquer(s, -1, 600.0), Torquer(s, 0, kOnset + kLength); });
  ExpectSameRoll(*c, *d);
  EXPECT_EQ(c->history()[c->history().LowerBound(kOnset + 900.0)][kChTorquer], -1.0);
}

TEST(SessionFaults, GeomagneticDisturbanceActsLikeAStrongerField) {
  sim::Scenario faulty = OpenLoop();
  sim::FaultSpec f = Spec(sim::FaultKind::kGeomagneticDisturbance, 2.5);
  f.at_s = 0.0;
  f.duration_s = 0.0;
  faulty.faults = {f};
  sim::Scenario twin = OpenLoop();
  twin.environment.field_Bz_T *= 2.5;
  auto a = RunFor(faulty, [](Session& s) { Torquer(s, 1, 600.0); });
  auto b = RunFor(twin, [](Session& s) { Torquer(s, 1, 600.0); });
  ExpectSameRoll(*a, *b);
}

TEST(SessionFaults, LiveInjectionAndClear) {
  Session s(Base());
  ASSERT_TRUE(s.AdvanceTo(100.0).ok());
  const int id = s.InjectFault(Spec(sim::FaultKind::kPivotStuck), "instructor");
  EXPECT_EQ(id, 1);
  ASSERT_EQ(s.faults().size(), 1u);
  EXPECT_EQ(s.faults()[0].start, kOnset);
  sim::FaultSpec now = Spec(sim::FaultKind::kTelemetryGap);
  now.at_s = 0.0;  // in the past: starts now
  EXPECT_EQ(s.InjectFault(now, "instructor"), 2);
  EXPECT_EQ(s.faults()[1].start, 100.0);
  EXPECT_TRUE(s.faults()[1].active);
  ASSERT_TRUE(s.AdvanceTo(200.0).ok());
  EXPECT_EQ(s.history().latest()[kChT], 100.0);
  EXPECT_TRUE(s.ClearFault(2));
  EXPECT_FALSE(s.ClearFault(2));
  ASSERT_TRUE(s.AdvanceTo(210.0).ok());
  EXPECT_EQ(s.history().latest()[kChT], 210.0);
  EXPECT_THROW(s.InjectFault(Spec(sim::FaultKind::kUplinkDelay, -1.0), "instructor"), std::invalid_argument);
  const nlohmann::ordered_json summary = s.InstructorSummary();
  EXPECT_EQ(summary["faults"].size(), 2u);
  EXPECT_EQ(summary["frames_lost"], 50);  // 102 .. 200 s (the frame at 200 s came before the clear)
  ExpectFaultHiddenFromOperator(s);
}

}  // namespace
}  // namespace tiltops::control
