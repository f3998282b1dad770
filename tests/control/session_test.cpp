// The session: the one command path (validation, life cycle, holds, uplink delay), the
// pivot pair's timing and rate, and determinism under any way of stepping the clock.
#include "control/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

sim::Scenario Quiet() {
  sim::Scenario s = testing::KoreasatScenario();
  s.initial.roll_rad = 0.0;
  s.initial.yaw_rad = 0.0;
  s.initial.pitch_rad = 0.0;
  return s;
}

std::vector<const Command*> OfKind(const Session& session, CommandKind kind) {
  std::vector<const Command*> out;
  for (const Command& c : session.queue().retained()) if (c.kind == kind) out.push_back(&c);
  return out;
}

TEST(Session, PivotPairTimingAndRateFollowEq37) {
  sim::Scenario s = Quiet();
  s.control.pivot.lead_s = 0.0;  // the paper's law exactly
  s.control.feedback = sim::FeedbackSource::kTruth;
  s.control.torquer.enabled = false;
  s.initial.roll_rad = rad(0.2);
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(s.control.pivot.first_s + 1.0).ok());
  const auto pairs = OfKind(session, CommandKind::kPivotPair);
  ASSERT_FALSE(pairs.empty());
  const Command first = *pairs.front();  // a copy: the queue grows as the clock runs
  ASSERT_EQ(first.state, CommandState::kExecuted) << first.reason;
  EXPECT_EQ(first.t_executed, s.control.pivot.first_s);
  EXPECT_EQ(first.source, CommandSource::kGroundLoop);
  // Eq. 37: γ̇ = (φ_c − φ_ref)/(2τ) with φ_c the (true) roll at arming.
  const double roll_ref = session.reference().At(first.t_armed).paper.roll_rad;
  const double roll_now = session.history().latest()[kChRoll] * kDegToRad;  // frame at 60 s
  EXPECT_NEAR(first.rate, (roll_now - roll_ref) / (2.0 * s.control.pivot.tau_s), 2e-7);
  // Two pulses τ long, half a nutation period apart, on the actuator timeline.
  EXPECT_NEAR(first.gap, session.half_nutation_s(), 1e-9);
  EXPECT_NEAR(session.half_nutation_s(), 110.0, 3.0);
  const sim::ActuatorTimeline& tl = session.truth().timeline();
  const double t0 = first.t_executed;
  EXPECT_NEAR(tl.At(t0 + 1.0).pivot_rate, first.rate, 1e-15);
  EXPECT_EQ(tl.At(t0 + first.tau + 1.0).pivot_rate, 0.0);
  EXPECT_NEAR(tl.At(t0 + first.gap + 1.0).pivot_rate, first.rate, 1e-15);
  EXPECT_EQ(tl.At(t0 + first.gap + first.tau + 1.0).pivot_rate, 0.0);
  // After the pair: the pivot moved by 2 γ̇ τ and the roll sits on the reference.
  ASSERT_TRUE(session.AdvanceTo(t0 + 900.0).ok());
  EXPECT_NEAR(session.truth().state()(sim::kPivot), 2.0 * first.rate * first.tau, 1e-9);
  EXPECT_NEAR(session.truth().state()(sim::kRoll), session.reference().At(t0 + 900.0).paper.roll_rad, rad(0.03));
}

TEST(Session, OutOfLimitCommandsAreRejectedNotClamped) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(10.0).ok());
  CommandRequest step;
  step.kind = CommandKind::kPivotStep;
  step.value = rad(9.0);  // beyond ±2 × 4°: refused at once
  SubmitResult r = session.Submit(step);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("within"), std::string::npos) << r.message;
  EXPECT_EQ(session.queue().Find(r.id)->state, CommandState::kRejected);
  // Within the static range but past the pivot's travel from where it is: rejected when sent.
  step.value = rad(4.5);
  r = session.Submit(step);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(session.AdvanceTo(12.0).ok());
  const Command& c = *session.queue().Find(r.id);
  EXPECT_EQ(c.state, CommandState::kRejected);
  EXPECT_NE(c.reason.find("beyond its limit"), std::string::npos) << c.reason;
  EXPECT_EQ(session.truth().state()(sim::kPivot), 0.0) << "never clamped: nothing moved";
  // A manual pair above the rate limit.
  CommandRequest pair;
  pair.kind = CommandKind::kPivotPair;
  pair.rate = rad(0.2);
  r = session.Submit(pair);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("rate"), std::string::npos);
  // Torquer polarity out of range.
  CommandRequest tq;
  tq.kind = CommandKind::kTorquer;
  tq.polarity = 2;
  EXPECT_FALSE(session.Submit(tq).ok);
  // Every rejection is in the log with its reason.
  int logged = 0;
  for (const Event& e : session.events().retained()) {
    if (e.kind == EventKind::kCommand && e.text.find("rejected") != std::string::npos) ++logged;
  }
  EXPECT_EQ(logged, 4);
}

TEST(Session, ClosedLoopPairsObeyTheRateLimitToo) {
  // A 3° roll error wants 2.6°/20 s > 0.1°/s: the pair is rejected, the pivot does not move.
  sim::Scenario s = Quiet();
  s.control.feedback = sim::FeedbackSource::kTruth;
  s.control.torquer.enabled = false;
  s.initial.roll_rad = rad(3.0);
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(s.control.pivot.first_s + 1.0).ok());
  const Command first = *OfKind(session, CommandKind::kPivotPair).front();
  EXPECT_EQ(first.state, CommandState::kRejected);
  EXPECT_NE(first.reason.find("beyond the limit"), std::string::npos) << first.reason;
  EXPECT_EQ(session.truth().state()(sim::kPivot), 0.0);
}

TEST(Session, ClosedLoopPairHonoursItsOwnPulseDuration) {
  sim::Scenario s = Quiet();
  s.control.feedback = sim::FeedbackSource::kTruth;
  s.control.pivot.lead_s = 0.0;
  s.control.pivot.enabled = false;
  s.initial.roll_rad = rad(0.3);
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(10.0).ok());
  CommandRequest pair;
  pair.kind = CommandKind::kPivotPair;
  pair.closed_loop = true;
  pair.tau = 5.0;
  const SubmitResult r = session.Submit(pair);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(session.AdvanceTo(400.0).ok());
  const Command& c = *session.queue().Find(r.id);
  ASSERT_EQ(c.state, CommandState::kExecuted) << c.reason;
  const double roll_then = session.history()[session.history().LowerBound(10.0)][kChRoll] * kDegToRad;
  const double wanted = roll_then - session.reference().At(10.0).paper.roll_rad;  // Eq. 37's Δγ
  EXPECT_NEAR(c.rate * 2.0 * 5.0, wanted, rad(0.002));
  EXPECT_NEAR(session.truth().state()(sim::kPivot), wanted, rad(0.002));
}

TEST(Session, WithAnUplinkDelayASentPivotCommandKeepsThePivotBusy) {
  sim::Scenario s = Quiet();
  s.control.uplink_delay_s = 60.0;
  s.control.pivot.enabled = false;
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(10.0).ok());
  CommandRequest step;
  step.kind = CommandKind::kPivotStep;
  step.value = rad(0.1);
  const SubmitResult a = session.Submit(step);
  step.t_tag = 14.0;
  const SubmitResult b = session.Submit(step);
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_TRUE(session.AdvanceTo(200.0).ok());
  EXPECT_EQ(session.queue().Find(a.id)->state, CommandState::kExecuted);
  EXPECT_EQ(session.queue().Find(b.id)->state, CommandState::kRejected);
  EXPECT_NE(session.queue().Find(b.id)->reason.find("busy"), std::string::npos);
  EXPECT_NEAR(session.truth().state()(sim::kPivot), rad(0.1), 1e-9);
}

TEST(Session, TorquerLogicSendsOneCommandAtATimeThroughADelay) {
  sim::Scenario s = testing::KoreasatScenario();
  s.control.uplink_delay_s = 60.0;
  Session session(s);
  ASSERT_TRUE(session.AdvanceTo(6 * 3600.0).ok());
  const auto torquer = OfKind(session, CommandKind::kTorquer);
  ASSERT_FALSE(torquer.empty());
  for (size_t i = 1; i < torquer.size(); ++i) {
    EXPECT_NE(torquer[i]->polarity, torquer[i - 1]->polarity) << "#" << torquer[i]->id << " repeats";
    EXPECT_GE(torquer[i]->t_created, torquer[i - 1]->t_executed);
  }
}

TEST(Session, HoldSuspendsAutomaticCommandsAndReleaseResumesThem) {
  sim::Scenario s = Quiet();
  Session session(s);
  session.Hold(Axis::kPivot, CommandSource::kOperator, "operator");
  ASSERT_TRUE(session.AdvanceTo(2 * 3600.0).ok());
  int suspended = 0, executed = 0;
  for (const Command* c : OfKind(session, CommandKind::kPivotPair)) {
    if (c->state == CommandState::kCancelled && c->reason.find("suspended") != std::string::npos) ++suspended;
    if (c->state == CommandState::kExecuted) ++executed;
  }
  EXPECT_EQ(suspended, 4);  // 60 s, 30, 60, 90 min
  EXPECT_EQ(executed, 0);
  EXPECT_EQ(session.truth().state()(sim::kPivot), 0.0);
  // The operator's own command goes through while held.
  CommandRequest step;
  step.kind = CommandKind::kPivotStep;
  step.value = rad(-0.1);
  ASSERT_TRUE(session.Submit(step).ok);
  ASSERT_TRUE(session.AdvanceTo(2 * 3600.0 + 10.0).ok());
  EXPECT_NEAR(session.truth().state()(sim::kPivot), rad(-0.1), 1e-9);
  session.Release(Axis::kPivot, CommandSource::kOperator, "operator");
  ASSERT_TRUE(session.AdvanceTo(3 * 3600.0).ok());
  executed = 0;
  for (const Command* c : OfKind(session, CommandKind::kPivotPair)) {
    if (c->state == CommandState::kExecuted) ++executed;
  }
  EXPECT_EQ(executed, 2);  // 2:00:60 and 2:30:60
}

TEST(Session, UplinkDelayExecutesLater) {
  sim::Scenario s = Quiet();
  s.control.uplink_delay_s = 7.0;
  Session session(s);
  CommandRequest tq;
  tq.kind = CommandKind::kTorquer;
  tq.polarity = 1;
  tq.t_tag = 100.0;
  session.SetTorquerAuto(false, CommandSource::kOperator, "operator");
  const SubmitResult r = session.Submit(tq);
  ASSERT_TRUE(r.ok);
  ASSERT_TRUE(session.AdvanceTo(104.0).ok());
  EXPECT_EQ(session.queue().Find(r.id)->state, CommandState::kSent);
  EXPECT_EQ(session.truth().inputs().torquer_polarity, 0);
  ASSERT_TRUE(session.AdvanceTo(110.0).ok());
  EXPECT_EQ(session.queue().Find(r.id)->state, CommandState::kExecuted);
  EXPECT_EQ(session.queue().Find(r.id)->t_executed, 107.0);
  EXPECT_EQ(session.truth().inputs().torquer_polarity, 1);
}

TEST(Session, CancelOnlyWhatHasNotBeenSent) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(0.0).ok());
  const Command* pair = session.queue().Upcoming().front();
  const int id = pair->id;
  EXPECT_TRUE(session.Cancel(id, CommandSource::kOperator, "operator").ok);
  EXPECT_EQ(session.queue().Find(id)->state, CommandState::kCancelled);
  EXPECT_FALSE(session.Cancel(id, CommandSource::kOperator, "operator").ok);
  EXPECT_FALSE(session.Cancel(99999, CommandSource::kOperator, "operator").ok);
}

TEST(Session, PitchBiasShiftsTheUplinkedReference) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(100.0).ok());
  const double before = session.truth().inputs().pitch_ref;
  CommandRequest bias;
  bias.kind = CommandKind::kPitchBias;
  bias.value = rad(0.02);
  ASSERT_TRUE(session.Submit(bias).ok);
  ASSERT_TRUE(session.AdvanceTo(101.0).ok());
  EXPECT_NEAR(session.truth().inputs().pitch_ref - before, rad(0.02), 1e-12);
  ASSERT_TRUE(session.AdvanceTo(2000.0).ok());
  EXPECT_NEAR(session.truth().state()(sim::kPitch), session.reference().At(2000.0).paper.pitch_rad + rad(0.02), rad(0.002));
}

TEST(Session, ClockSteppingNeverChangesTheNumbers) {
  // A console advances by wall time × warp, a headless run by hours: same numbers.
  Session a(testing::KoreasatScenario()), b(testing::KoreasatScenario());
  ASSERT_TRUE(a.AdvanceTo(7200.0).ok());
  for (double t = 0.37; t < 7200.0; t += 13.71) ASSERT_TRUE(b.AdvanceTo(t).ok());
  ASSERT_TRUE(b.AdvanceTo(7200.0).ok());
  ASSERT_EQ(a.history().size(), b.history().size());
  for (size_t i = 0; i < a.history().size(); ++i) {
    ASSERT_EQ(a.history()[i], b.history()[i]) << "frame " << i;
  }
}

}  // namespace
}  // namespace tiltops::control
