// Command verification, as Yamcs' command verifiers and COSMOS' `cmd` + `wait_check` do
// it: a command that has executed on board (as far as the ground knows: sent, and the
// uplink delay has passed) has an expected effect in telemetry within a window, and ends
// `verified` or `failed` with what telemetry showed. Only telemetry is read (the pivot
// potentiometer, the torquer current flag, the pitch estimate): never truth.
//
//   pivot pair   the telemetered pivot moved by Δγ = 2·γ̇·τ (Eq. 27–28: two pulses half a
//                nutation period apart) once both pulses are over, within
//                max(pivot_tol_frac·|Δγ|, pivot_tol_deg), at a frame in
//                [t_exec + gap + τ, t_exec + gap + τ + pivot_window_s]
//   pivot step   moved by Δγ after |Δγ|/γ̇_max, same tolerance and window
//   torquer      the telemetered torquer flag equals the commanded polarity at a frame in
//                (t_exec, t_exec + torquer_window_s]
//   pitch ref /  the pitch estimate within pitch_tol_deg of the uplinked reference law
//   pitch bias   θ_ref + θ̇_ref·(t − t_exec) at a frame in [t_exec + pitch_settle_s,
//                t_exec + pitch_settle_s + pitch_window_s]; checked only once the run has
//                settled (tolerances.settle_s), as the pointing limits are: during the
//                acquisition the pitch is not expected to follow yet.
// A newer command of the same axis supersedes a pending one (its expected state no longer
// holds): the older ends without a verdict (state back to none, reason "superseded").
#pragma once

#include <string>
#include <vector>

#include "control/command.hpp"
#include "control/telemetry_history.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

struct VerificationParams {
  double pivot_tol_deg = 0.005;    // absolute floor of the pivot tolerance
  double pivot_tol_frac = 0.1;     // of |Δγ|
  double pivot_window_s = 20.0;    // after the motion should be over
  double pivot_rate_max_rad_s = 0.0;
  double torquer_window_s = 6.0;   // three 2-s frames
  double pitch_settle_s = 40.0;
  double pitch_window_s = 60.0;
  double pitch_tol_deg = 0.05;
  double pitch_from_s = 0.0;       // pitch commands executed before this are not checked
};

// The defaults above scaled to the scenario: windows of 10 and 3 telemetry periods,
// pitch tolerance max(10 × tolerances.pitch_rms, 6 σ of the Earth sensor), checks from
// tolerances.settle_s.
VerificationParams DefaultVerificationParams(const sim::Scenario& scenario);

// What the ground knows at execution besides the command itself.
struct ExecutionContext {
  double pivot_tlm_rad = 0.0;   // the latest telemetered pivot
  double pitch_ref_rad = 0.0;   // the uplinked pitch reference after this command
  double pitch_rate_rad_s = 0.0;
};

struct VerificationOutcome {
  int command_id = 0;
  CommandKind kind = CommandKind::kPitchReference;
  VerificationState state = VerificationState::kNone;
  double t_s = 0.0;
  std::string reason;
};

class CommandVerifier {
 public:
  explicit CommandVerifier(VerificationParams params) : p_(params) {}

  // c has just executed at t. Returns the state it starts in (pending, or none when no
  // check applies) and, in `superseded`, the pending commands it replaces.
  VerificationState Start(const Command& c, double t, const ExecutionContext& ctx,
                          std::vector<VerificationOutcome>* superseded);
  // A telemetry frame arrived: every pending check it decides, in command order.
  std::vector<VerificationOutcome> OnFrame(const FrameRecord& r);
  size_t pending() const { return pending_.size(); }
  const VerificationParams& params() const { return p_; }

 private:
  struct Pending {
    int id = 0;
    CommandKind kind = CommandKind::kPitchReference;
    double t_exec = 0.0, t_from = 0.0, t_until = 0.0;
    double pivot_before_deg = 0.0, delta_deg = 0.0, tol_deg = 0.0;  // pivot
    int polarity = 0;                                                // torquer
    double ref_deg = 0.0, rate_deg_s = 0.0;                          // pitch
  };
  // Decided by frame r: verified, failed, or none (still pending).
  VerificationOutcome Judge(const Pending& p, const FrameRecord& r) const;

  VerificationParams p_;
  std::vector<Pending> pending_;
};

}  // namespace tiltops::control
