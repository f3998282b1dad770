// The session's command path (docs/design.md "One command path"): validation against the
// spacecraft's limits and the predicted state, submission, the state transitions, arming and
// sending over the space link, execution on the truth, and the commands due at each instant.
#include "control/session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "control/pivot_feed_forward.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

constexpr double kPitchBiasLimit_rad = 1.0 * kDegToRad;
constexpr double kPitchReferenceLimit_rad = 2.0 * kDegToRad;

}  // namespace

// --------------------------------------------------------------------------- commands

std::string Session::ValidateStatic(const Command& c) const {
  const auto& sc = scenario_.spacecraft;
  if (!std::isfinite(c.t_tag)) return "time tag is not a number";
  if (c.t_tag < t_ - 1e-9) return fmt::format("time tag {:.1f} s is in the past (now {:.1f} s)", c.t_tag, t_);
  switch (c.kind) {
    case CommandKind::kPitchReference:
      if (!std::isfinite(c.value) || std::abs(c.value) > kPitchReferenceLimit_rad)
        return fmt::format("pitch reference {:+.4f} deg beyond ±{:.1f} deg", deg(c.value), deg(kPitchReferenceLimit_rad));
      break;
    case CommandKind::kPitchBias:
      if (!std::isfinite(c.value) || std::abs(c.value) > kPitchBiasLimit_rad)
        return fmt::format("pitch bias {:+.4f} deg beyond ±{:.1f} deg", deg(c.value), deg(kPitchBiasLimit_rad));
      break;
    case CommandKind::kPivotPair:
      if (!(c.tau > 0.0) || c.tau >= c.gap) return fmt::format("pulse duration {:.1f} s must be in (0, {:.1f}) s", c.tau, c.gap);
      if (!c.closed_loop && (!std::isfinite(c.rate) || std::abs(c.rate) > sc.pivot_rate_max_rad_s))
        return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
      break;
    case CommandKind::kPivotStep:
      if (!std::isfinite(c.value) || c.value == 0.0 || std::abs(c.value) > 2.0 * sc.pivot_max_rad)
        return fmt::format("pivot step {:+.3f} deg must be non-zero and within ±{:.2f} deg", deg(c.value), deg(2.0 * sc.pivot_max_rad));
      if (c.closed_loop && !(std::abs(c.rate) <= sc.pivot_rate_max_rad_s))  // the continuous feed-forward's own rate
        return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
      break;
    case CommandKind::kTorquer:
      if (c.polarity < -1 || c.polarity > 1) return fmt::format("torquer polarity {} must be -1, 0 or +1", c.polarity);
      break;
  }
  return {};
}

std::string Session::ValidateAtSend(const Command& c) const {
  if (std::string e = ValidateStatic(c); !e.empty()) return e;
  if (AxisOf(c.kind) == Axis::kPivot) {
    const auto& sc = scenario_.spacecraft;
    // Closed-loop rates are known only now: the rate limit applies to every pair.
    if (c.kind == CommandKind::kPivotPair && !(std::abs(c.rate) <= sc.pivot_rate_max_rad_s)) {
      return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
    }
    const double busy = link_.commanded().PivotBusyUntil();
    // (a feed-forward pulse ends at the next update up to rounding: 1 ns is not "busy")
    if (busy > t_ + 1e-9) return fmt::format("pivot busy until t={:.1f} s (a pulse is still running)", busy);
    for (const Command* other : queue_.Upcoming()) {
      if (other->id != c.id && other->state == CommandState::kSent && AxisOf(other->kind) == Axis::kPivot) {
        return fmt::format("pivot busy: #{} is on its way (executes at t={:.1f} s)", other->id,
                      other->t_sent + scenario_.control.uplink_delay_s);
      }
    }
    const double end = ProjectedPivot() + c.pivot_delta();
    if (std::abs(end) > sc.pivot_max_rad + 1e-12)
      return fmt::format("pivot would reach {:+.3f} deg, beyond its limit ±{:.2f} deg", deg(end), deg(sc.pivot_max_rad));
  }
  return {};
}

std::string Session::ValidatePredicted(const Command& c) const {
  if (AxisOf(c.kind) != Axis::kPivot) return {};
  // The pivot when c runs: where it is going now, plus every open pivot command due before
  // c that will run (automatic ones on a held axis are cancelled when due).
  double pivot = ProjectedPivot();
  for (const Command* o : queue_.Upcoming()) {
    if (AxisOf(o->kind) != Axis::kPivot || o->state == CommandState::kSent || o->t_tag > c.t_tag) continue;
    if (!queue_.Suspension(*o).empty()) continue;
    pivot += o->pivot_delta();
  }
  const double end = pivot + c.pivot_delta();
  const double limit = scenario_.spacecraft.pivot_max_rad;
  if (std::abs(end) > limit + 1e-12)
    return fmt::format("pivot would reach {:+.3f} deg at t={:.1f} s, beyond its limit ±{:.2f} deg", deg(end), c.t_tag, deg(limit));
  return {};
}

std::string Session::ValidateRequest(const CommandRequest& request) const {
  const Command c = MakeCommand(request);
  if (std::string e = ValidateStatic(c); !e.empty()) return e;
  return ValidatePredicted(c);
}

Command Session::MakeCommand(const CommandRequest& r) const {
  Command c;
  c.kind = r.kind;
  c.source = r.source;
  c.origin = r.origin;
  c.t_tag = std::isnan(r.t_tag) ? t_ : r.t_tag;
  c.t_created = t_;
  c.value = r.value;
  c.polarity = r.polarity;
  c.closed_loop = r.closed_loop;
  c.why = r.why;
  c.orbit_knowledge = orbit_updates_;  // issue 13: K<n> of orbit_knowledge_id()
  if (c.kind == CommandKind::kPivotPair) {
    c.tau = std::isnan(r.tau) ? scenario_.control.pivot.tau_s : r.tau;
    c.gap = half_nutation_s_;
    if (c.closed_loop) {
      // What the plan expects (a plan may pass its own prediction as the rate).
      const double predicted = std::isfinite(r.rate)
                                   ? r.rate
                                   : pivot_.Predict(c.t_tag, scenario_.control.pivot.interval_s, reference_, c.tau).rate_rad_s;
      c.planned = predicted;
      c.rate = predicted;
    } else {
      c.rate = r.rate;
      c.planned = r.rate;
    }
  } else if (c.kind == CommandKind::kPivotStep && c.closed_loop) {
    // The continuous feed-forward: planned on the ideal profile, recomputed when sent.
    const PivotFeedForwardStep s = PredictPivotFeedForward(c.t_tag, scenario_.control.pivot.update_s,
                                                           scenario_.control.uplink_delay_s, pivot_, reference_);
    c.value = s.delta_rad;
    c.rate = s.rate_rad_s;
    c.tau = s.duration_s;
    c.planned = c.value;
  } else if (c.kind == CommandKind::kTorquer) {
    c.planned = c.polarity;
  } else {
    c.rate = std::isnan(r.rate) ? 0.0 : r.rate;
    c.planned = c.value;
  }
  return c;
}

SubmitResult Session::Submit(const CommandRequest& r) {
  Command c = MakeCommand(r);
  std::string error = ValidateStatic(c);
  if (error.empty() && r.check_predicted) error = ValidatePredicted(c);
  if (!error.empty()) c.state = CommandState::kRejected;
  const int id = queue_.Add(c);
  Command& stored = *queue_.Find(id);
  if (!error.empty()) {
    stored.reason = error;
    stored.t_closed = t_;
    Log(EventKind::kCommand, stored.origin,
        fmt::format("#{} {} rejected: {}", id, ToString(stored.kind), error.c_str()), id);
    return {false, id, error};
  }
  if (stored.kind != CommandKind::kPitchReference) {
    Log(EventKind::kCommand, stored.origin,
        fmt::format("#{} {} planned for t={:.1f} s ({}) by {}", id, ToString(stored.kind), stored.t_tag,
               DescribeArgs(stored).c_str(), ToString(stored.source)),
        id);
  }
  // The ground loop's own accepted commands (pitch updates every 20 s, torquer switches,
  // the pivot schedule's pairs) go without the reply text: nothing reads it, and
  // formatting it was a tenth of a pitch cycle.
  if (r.source == CommandSource::kGroundLoop) return {true, id, {}};
  return {true, id, fmt::format("#{} {} planned for t={:.1f} s", id, ToString(stored.kind), stored.t_tag)};
}

SubmitResult Session::Cancel(int id, CommandSource source, const std::string& origin, const std::string& why) {
  Command* c = queue_.Find(id);
  if (c == nullptr) return {false, id, fmt::format("no command #{}", id)};
  if (!c->is_open()) return {false, id, fmt::format("command #{} is already {}", id, ToString(c->state))};
  if (c->state == CommandState::kSent) return {false, id, fmt::format("command #{} has been sent; it cannot be recalled", id)};
  Transition(*c, CommandState::kCancelled,
             "cancelled by " + origin + " (" + std::string(ToString(source)) + ")" + (why.empty() ? "" : ": " + why));
  return {true, id, fmt::format("#{} cancelled", id)};
}

void Session::Transition(Command& c, CommandState state, const std::string& reason) {
  queue_.Transition(c.id, state, t_, reason);
  // Routine pitch-reference updates are logged only when something goes wrong.
  if (c.kind == CommandKind::kPitchReference && (state == CommandState::kArmed || state == CommandState::kSent ||
                                                 state == CommandState::kExecuted)) {
    return;
  }
  std::string text = fmt::format("#{} {} {}", c.id, ToString(c.kind), ToString(state));
  if (state == CommandState::kArmed || state == CommandState::kExecuted) text += " " + DescribeArgs(c);
  if (!reason.empty()) text += ": " + reason;
  if (state == CommandState::kArmed && !c.why.empty()) text += " — " + c.why;
  Log(EventKind::kCommand, c.origin, text, c.id);
}

bool Session::ArmAndSend(Command& c) {
  if (c.closed_loop && c.kind == CommandKind::kPivotPair) {
    // Eq. 37 (with the optional lead): the rate from the attitude at arming time.
    const Eigen::Vector3d att = FeedbackAttitude();
    const PivotPairCommand p = pivot_.Compute(t_, att(1), att(0), ProjectedPivot(), reference_, c.tau);
    c.rate = p.rate_rad_s;
    c.why = fmt::format("roll {} {:+.3f} deg, predicted {:+.3f} deg at +{:.0f} min, ref {:+.3f} deg",
                   scenario_.control.feedback == sim::FeedbackSource::kTruth ? "true" : "est", deg(p.roll_now_rad),
                   deg(p.roll_predicted_rad), pivot_.lead_s() / 60.0, deg(p.roll_target_rad));
  } else if (c.closed_loop && c.kind == CommandKind::kPivotStep) {
    // From the pivot where it will be when the pulse arrives onto γ* at the next update.
    const PivotFeedForwardStep s = CalcPivotFeedForward(t_, scenario_.control.pivot.update_s,
                                                        scenario_.control.uplink_delay_s, ProjectedPivot(), pivot_, reference_);
    c.value = s.delta_rad;
    c.rate = s.rate_rad_s;
    c.tau = s.duration_s;
    c.why = fmt::format("feed-forward to the ideal pivot {:+.4f} deg at +{:.0f} s", deg(s.target_rad),
                        scenario_.control.pivot.update_s);
  }
  switch (c.kind) {
    case CommandKind::kPivotPair: c.final_value = c.rate; break;
    case CommandKind::kTorquer: c.final_value = c.polarity; break;
    default: c.final_value = c.value; break;
  }
  Transition(c, CommandState::kArmed);
  if (const std::string e = ValidateAtSend(c); !e.empty()) {
    Transition(c, CommandState::kRejected, e);
    if (c.source == CommandSource::kOperator) {
      // Accepted when the operator typed it, refused now: an alarm, not just a log line.
      const Alarm& a = alarms_.RaiseEvent(
          t_, fmt::format("command_rejected#{}", c.id),
          fmt::format("#{} {} rejected when sent: {}", c.id, ToString(c.kind), e.c_str()));
      Log(EventKind::kAlarm, "session", a.text, c.id);
    }
    return false;
  }
  Transition(c, CommandState::kSent);
  return true;
}

void Session::Execute(Command& c) {
  switch (c.kind) {
    case CommandKind::kPitchReference:
      pitch_ref_uplinked_ = c.value + pitch_bias_;
      pitch_rate_uplinked_ = c.rate;
      c.final_value = pitch_ref_uplinked_;
      link_.SetPitchReference(pitch_ref_uplinked_, c.rate);
      break;
    case CommandKind::kPitchBias: {
      const double delta = c.value - pitch_bias_;
      pitch_bias_ = c.value;
      pitch_ref_uplinked_ += delta;
      link_.SetPitchReference(pitch_ref_uplinked_, pitch_rate_uplinked_);
      break;
    }
    case CommandKind::kPivotPair:
      last_pivot_pair_t_ = t_;
      link_.AddPivotPulse({t_, t_ + c.tau, c.rate});
      link_.AddPivotPulse({t_ + c.gap, t_ + c.gap + c.tau, c.rate});
      break;
    case CommandKind::kPivotStep: {
      if (c.closed_loop) {  // the continuous feed-forward: its own rate, until the next update
        link_.AddPivotPulse({t_, t_ + c.tau, c.rate});
        break;
      }
      const double rate_max = scenario_.spacecraft.pivot_rate_max_rad_s;
      link_.AddPivotPulse({t_, t_ + std::abs(c.value) / rate_max, std::copysign(rate_max, c.value)});
      break;
    }
    case CommandKind::kTorquer:
      commanded_polarity_ = c.polarity;
      link_.SetTorquerPolarity(c.polarity);
      if (c.source != CommandSource::kGroundLoop) torquer_.Reset(c.polarity);
      break;
  }
  Transition(c, CommandState::kExecuted);
  StartVerification(c);
}

void Session::ProcessDueCommands() {
  const double delay = scenario_.control.uplink_delay_s;
  if (queue_.NextEventTime(delay) > t_) return;
  // Commands may be added while we work (none are removed): loop until nothing is due.
  for (bool again = true; again;) {
    again = false;
    for (const Command* view : queue_.Upcoming()) {
      Command& c = *queue_.Find(view->id);
      if ((c.state == CommandState::kPlanned || c.state == CommandState::kArmed) && c.t_tag <= t_) {
        if (std::string why = queue_.Suspension(c); !why.empty()) {  // a hold, another's claim (issue 29)
          Transition(c, CommandState::kCancelled, why);
          again = true;
          continue;
        }
        if (ArmAndSend(c)) {
          if (delay <= 0.0) Execute(c);
        }
        again = true;
      } else if (c.state == CommandState::kSent && c.t_sent + delay <= t_) {
        Execute(c);
        again = true;
      }
    }
  }
}

}  // namespace tiltops::control
