#include "control/command_verification.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "sim/units.hpp"

namespace tiltops::control {

VerificationParams DefaultVerificationParams(const sim::Scenario& s) {
  VerificationParams p;
  const double frame = s.sensors.telemetry_period_s;
  p.pivot_window_s = 10.0 * frame;
  p.torquer_window_s = 3.0 * frame;
  p.pivot_rate_max_rad_s = s.spacecraft.pivot_rate_max_rad_s;
  const double sigma_es_deg = deg(std::sqrt(std::max(0.0, s.sensors.earth_sensor_noise_var_rad2)));
  p.pitch_tol_deg = std::max({10.0 * deg(s.tolerances.pitch_rms_rad), 6.0 * sigma_es_deg, 0.01});
  p.pitch_from_s = s.tolerances.settle_s;
  return p;
}

VerificationState CommandVerifier::Start(const Command& c, double t, const ExecutionContext& ctx,
                                         std::vector<VerificationOutcome>* superseded) {
  Pending p;
  p.id = c.id;
  p.kind = c.kind;
  p.t_exec = t;
  switch (c.kind) {
    case CommandKind::kPivotPair:
    case CommandKind::kPivotStep: {
      const double span = c.kind == CommandKind::kPivotPair
                              ? c.gap + c.tau
                              : (p_.pivot_rate_max_rad_s > 0.0 ? std::abs(c.value) / p_.pivot_rate_max_rad_s : 0.0);
      p.pivot_before_deg = deg(ctx.pivot_tlm_rad);
      p.delta_deg = deg(c.pivot_delta());
      p.tol_deg = std::max(p_.pivot_tol_frac * std::abs(p.delta_deg), p_.pivot_tol_deg);
      p.t_from = t + span;
      p.t_until = p.t_from + p_.pivot_window_s;
      break;
    }
    case CommandKind::kTorquer:
      p.polarity = c.polarity;
      p.t_from = t;  // strictly after: the frame at t came before the command
      p.t_until = t + p_.torquer_window_s;
      break;
    case CommandKind::kPitchReference:
    case CommandKind::kPitchBias:
      if (t < p_.pitch_from_s) return VerificationState::kNone;
      p.ref_deg = deg(ctx.pitch_ref_rad);
      p.rate_deg_s = deg(ctx.pitch_rate_rad_s);
      p.t_from = t + p_.pitch_settle_s;
      p.t_until = p.t_from + p_.pitch_window_s;
      break;
  }
  // Only the pitch updates may overlap (each checks its own law); a pivot or torquer
  // command replaces the expectation of the one before it on its axis.
  if (AxisOf(c.kind) != Axis::kPitch) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (AxisOf(it->kind) == AxisOf(c.kind)) {
        if (superseded != nullptr) {
          superseded->push_back({it->id, it->kind, VerificationState::kNone, t,
                                 fmt::format("superseded by #{} before its window closed", c.id)});
        }
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }
  pending_.push_back(p);
  return VerificationState::kPending;
}

VerificationOutcome CommandVerifier::Judge(const Pending& p, const FrameRecord& r) const {
  const double t = r[kChT];
  VerificationOutcome o{p.id, p.kind, VerificationState::kNone, t, {}};
  const bool last_chance = t >= p.t_until;
  switch (p.kind) {
    case CommandKind::kPivotPair:
    case CommandKind::kPivotStep: {
      if (t < p.t_from) return o;
      const double moved = r[kChPivot] - p.pivot_before_deg;
      const bool ok = std::abs(moved - p.delta_deg) <= p.tol_deg;
      if (!ok && !last_chance) return o;
      o.state = ok ? VerificationState::kVerified : VerificationState::kFailed;
      o.reason = fmt::format("pivot moved {:+.4f} deg in {:.0f} s, commanded {:+.4f} ± {:.4f} deg", moved,
                             t - p.t_exec, p.delta_deg, p.tol_deg);
      return o;
    }
    case CommandKind::kTorquer: {
      if (!(t > p.t_from)) return o;
      const double flag = r[kChTorquer];
      const bool ok = flag == static_cast<double>(p.polarity);
      if (!ok && !last_chance) return o;
      o.state = ok ? VerificationState::kVerified : VerificationState::kFailed;
      o.reason = fmt::format("torquer current flag {:+.0f} {:.0f} s after execution, commanded {:+}", flag,
                             t - p.t_exec, p.polarity);
      return o;
    }
    case CommandKind::kPitchReference:
    case CommandKind::kPitchBias: {
      if (t < p.t_from) return o;
      const double expected = p.ref_deg + p.rate_deg_s * (t - p.t_exec);
      const double off = r[kChPitchEst] - expected;
      const bool ok = std::abs(off) <= p_.pitch_tol_deg;
      if (!ok && !last_chance) return o;
      o.state = ok ? VerificationState::kVerified : VerificationState::kFailed;
      o.reason = fmt::format("pitch estimate {:+.4f} deg off the uplinked reference {:.0f} s after execution (tolerance {:.4f} deg)",
                             off, t - p.t_exec, p_.pitch_tol_deg);
      return o;
    }
  }
  return o;
}

std::vector<VerificationOutcome> CommandVerifier::OnFrame(const FrameRecord& r) {
  std::vector<VerificationOutcome> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    VerificationOutcome o = Judge(*it, r);
    if (o.state == VerificationState::kNone) {
      ++it;
      continue;
    }
    out.push_back(std::move(o));
    it = pending_.erase(it);
  }
  return out;
}

}  // namespace tiltops::control
