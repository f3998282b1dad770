// Detectors an operator relies on, computed from telemetry and the ground's own command
// record only (never truth). Each feeds one limit of control/limits.hpp, so its levels
// come from the scenario's `limits` section and the operator's `limit` command, and each
// alarm names the procedure that answers it:
//
//   limit           alarm              value                                      procedure
//   tlm_age         tlm_age            time since the last frame (a gap)          telemetry_gap
//   nis             ekf_divergence     mean NIS over 30 frames (consistency)      sensor_intrusion
//   pivot_disagree  pivot_disagree     |telemetered − expected pivot|, deg        pivot_anomaly
//   es_jump         earth_sensor_jump  Earth-sensor jump between frames beyond    sensor_intrusion
//                                      what the dynamics allow, deg
//   (event)         command_unverified a command failed its verification          pivot_anomaly for
//                                      (control/command_verification.hpp)         pivot commands
//
// Expected pivot: γ̂(t) = γ_anchor + Σ over executed pivot pulses of γ̇·|[t0, t1] ∩ [t_a, t]|
// (the pulses the ground commanded, Eq. 28's pair or a step at the rate limit), clamped to
// the travel. The anchor is the first frame's pivot, or the telemetered pivot when a
// procedure realigns it (a stuck or drifting pivot is then judged from there on).
//
// Earth-sensor plausibility: the innovation ν = z − h(x̂⁻) is what the Earth sensor says
// beyond what the dynamics predict from the previous frame (Eq. 36). For a consistent
// filter ν is white with variance S ≈ σ_es², so its mean over the last N = 15 frames (30 s)
// is N(0, S/N):
//   es_jump = max over roll, pitch of |mean ν over 15 frames|
// A step (a bias, a spike) shows at once; a Sun or Moon intrusion that ramps over minutes
// shows as the filter's lag behind it, long before the window NIS would (the mean of ν²
// needs a bias of 3 σ, the mean of ν 6/√15 = 1.5 σ). Default yellow 6·σ_es/√15 (false
// alarm ≈ 2e-9 a window), red twice that. Frames without Earth-sensor data (a dropout, the
// filter's mask) leave the window unfilled: NaN until 15 frames with data follow.
#pragma once

#include <deque>
#include <utility>
#include <vector>

#include "control/telemetry_history.hpp"
#include "sim/actuators.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

struct DetectionValues {
  double pivot_disagree_deg = 0.0;  // NaN: no frame yet
  double es_jump_deg = 0.0;         // NaN: fewer than 15 frames with Earth-sensor data in a row
};

inline constexpr int kInnovationFrames = 15;

class Detection {
 public:
  explicit Detection(const sim::Scenario& scenario);

  // A pivot pulse the ground commanded (executed on board as far as it knows).
  void AddExpectedPulse(const sim::PivotPulse& pulse);
  // A telemetry frame and the filter's Earth-sensor innovation for it (roll, pitch; rad;
  // NaN when the frame had none): the detector values.
  DetectionValues OnFrame(const FrameRecord& r, double roll_innovation_rad, double pitch_innovation_rad);
  // Take the telemetered pivot of the next frame as the new anchor.
  void RealignPivot() { realign_ = true; }
  // The pivot the ground expects at t (deg; NaN before the first frame).
  double ExpectedPivotDeg(double t) const;

 private:
  double pivot_max_deg_;
  bool anchored_ = false, realign_ = false;
  double t_anchor_ = 0.0, pivot_anchor_deg_ = 0.0;
  double done_deg_ = 0.0;  // pivot change of the pulses over since the anchor
  std::vector<sim::PivotPulse> pulses_;  // not yet over at the latest frame
  std::deque<std::pair<double, double>> innovations_;  // the last frames', rad
};

// Default yellow of es_jump (deg) for a scenario: 6·σ/√15 with σ² the larger of the
// Earth-sensor noise and the filter's R (roll), at least 0.001 deg.
double DefaultEarthSensorJumpDeg(const sim::Scenario& scenario);

}  // namespace tiltops::control
