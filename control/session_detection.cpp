// Session members of issue 11: command verification (control/command_verification.hpp)
// and the detectors (control/detection.hpp), run at one call site per frame
// (RunDetection, from ProcessFrame) and one per executed command (StartVerification).
#include "control/session.hpp"

#include <cmath>
#include <stdexcept>
#include <fmt/format.h>

#include "sim/units.hpp"

namespace tiltops::control {

void Session::StartVerification(const Command& c) {
  // The ground's own record of what the pivot should do (the pulses Execute commanded).
  if (c.kind == CommandKind::kPivotPair) {
    detection_.AddExpectedPulse({t_, t_ + c.tau, c.rate});
    detection_.AddExpectedPulse({t_ + c.gap, t_ + c.gap + c.tau, c.rate});
  } else if (c.kind == CommandKind::kPivotStep) {
    const double rate_max = scenario_.spacecraft.pivot_rate_max_rad_s;
    detection_.AddExpectedPulse({t_, t_ + std::abs(c.value) / rate_max, std::copysign(rate_max, c.value)});
  }
  ExecutionContext ctx;
  ctx.pivot_tlm_rad = pivot_tlm_rad_;
  ctx.pitch_ref_rad = pitch_ref_uplinked_;
  ctx.pitch_rate_rad_s = pitch_rate_uplinked_;
  std::vector<VerificationOutcome> superseded;
  const VerificationState state = verifier_.Start(c, t_, ctx, &superseded);
  for (const VerificationOutcome& o : superseded) ApplyVerification(o);
  Command* stored = queue_.Find(c.id);
  if (stored != nullptr) stored->verification = state;
}

void Session::ApplyVerification(const VerificationOutcome& o) {
  Command* c = queue_.Find(o.command_id);
  if (c == nullptr) return;
  c->verification = o.state;
  c->t_verified = o.t_s;
  c->verification_reason = o.reason;
  const bool pitch = AxisOf(c->kind) == Axis::kPitch;
  const bool failed = o.state == VerificationState::kFailed;
  const std::string what = o.state == VerificationState::kNone ? "not verified" : std::string(ToString(o.state));
  // Routine pitch updates are logged only when they fail (as their life cycle is).
  if (!(pitch && c->kind == CommandKind::kPitchReference && !failed)) {
    Log(EventKind::kCommand, c->origin,
        fmt::format("#{} {} {}{}: {}", c->id, ToString(c->kind), what, failed ? " verification" : "", o.reason), c->id);
  }
  if (pitch) {
    const bool first = failed && !pitch_verification_failing_;
    pitch_verification_failing_ = failed || (o.state == VerificationState::kNone && pitch_verification_failing_);
    if (!first) return;
  }
  if (!failed) return;
  const Axis axis = AxisOf(c->kind);
  const std::string procedure = axis == Axis::kPivot ? "pivot_anomaly" : axis == Axis::kTorquer ? "torquer_anomaly" : "";
  const Alarm& a = alarms_.RaiseEvent(
      t_, fmt::format("command_unverified#{}", c->id),
      fmt::format("#{} {} failed verification: {}", c->id, ToString(c->kind), o.reason), procedure);
  Log(EventKind::kAlarm, "session", a.text, c->id);
}

void Session::EvaluateLimit(LimitId id, double value) {
  const AlarmChange c = alarms_.Evaluate(t_, id, value, limits_);
  if (c.kind == AlarmChange::Kind::kRaised) Log(EventKind::kAlarm, "session", c.text);
  if (c.kind == AlarmChange::Kind::kCleared) Log(EventKind::kInfo, "session", c.text);
}

void Session::RunDetection(const FrameRecord& r) {
  for (const VerificationOutcome& o : verifier_.OnFrame(r)) ApplyVerification(o);
  // Ekf::innovation() is [θ, φ, h]; NaN or an h-only update: no Earth-sensor innovation.
  const bool earth = scenario_.estimator.enabled && !ekf_.EarthSensorMasked(t_) && std::isfinite(r[kChRollMeas]) &&
                     std::isfinite(r[kChPitchMeas]);
  const DetectionValues v = earth ? detection_.OnFrame(r, ekf_.innovation()(1), ekf_.innovation()(0))
                                  : detection_.OnFrame(r, kNaN, kNaN);
  // The window NIS over frames with Earth-sensor data only: a frame without (a dropout, the
  // mask) has nothing to test; a filter that lost its numbers (NaN with data) is infinite.
  if (earth) nis_window_.Add(std::isfinite(ekf_.nis()) ? ekf_.nis() : std::numeric_limits<double>::infinity());
  // A dropout: frames come, without roll and pitch.
  if (std::isfinite(r[kChRollMeas]) && std::isfinite(r[kChPitchMeas])) last_es_t_ = t_;
  EvaluateLimit(kLimEarthSensorAge, std::isfinite(last_es_t_) ? t_ - last_es_t_ : kNaN);
  // The coil-current flag against the polarity the ground commanded (a stuck or failed
  // driver; an uplink that lost or delayed the command).
  const double commanded = link_.commanded().At(t_).torquer_polarity;
  if (r[kChTorquer] == commanded || !scenario_.control.torquer.enabled) torquer_agreed_t_ = t_;
  EvaluateLimit(kLimTorquerDisagree, std::isfinite(torquer_agreed_t_) ? t_ - torquer_agreed_t_ : kNaN);
  EvaluateLimit(kLimPivotDisagree, v.pivot_disagree_deg);
  // Watched once the run has settled, as the pointing limits are: the filter's innovations
  // are not white while it converges from its initial state.
  EvaluateLimit(kLimEarthSensorJump, t_ >= limits_.settle_s() ? v.es_jump_deg : kNaN);
}

std::string Session::MaskEarthSensor(double from, double to, const std::string& origin) {
  if (!std::isfinite(from) || !std::isfinite(to) || !(to > from)) {
    throw std::invalid_argument(fmt::format("Earth-sensor mask: the window must end after it starts, got [{}, {}] s", from, to));
  }
  ekf_.MaskEarthSensor(from, to);
  const std::string text =
      fmt::format("Earth sensor masked in the filter from t={:.0f} s to t={:.0f} s ({:.0f} min): h-only updates", from, to,
                  (to - from) / 60.0);
  Log(EventKind::kProcedure, origin, text);
  return text;
}

void Session::RealignPivot(const std::string& origin) {
  detection_.RealignPivot();
  Log(EventKind::kProcedure, origin,
      fmt::format("expected pivot realigned on the telemetered {:+.4f} deg", deg(pivot_tlm_rad_)));
}

std::array<int, 4> Session::VerificationCounts() const {
  return queue_.Count().by_verification;
}

}  // namespace tiltops::control
