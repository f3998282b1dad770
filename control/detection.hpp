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
// Earth-sensor plausibility: between consecutive frames (Δt ≤ 1.5 periods) the measured
// roll and pitch change as the attitude does; the estimate's change over the same frame
// carries the dynamics (rates of a few µdeg/s), so
//   jump = max over roll, pitch of |Δ measured − Δ estimated|
// is noise, √2·σ_es, unless something other than the Earth is in the sensor. Default
// yellow 6·√2·σ_es (false alarm ≈ 2e-9 a frame), red twice that.
#pragma once

#include <vector>

#include "control/telemetry_history.hpp"
#include "sim/actuators.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

struct DetectionValues {
  double pivot_disagree_deg = 0.0;  // NaN: no frame yet
  double es_jump_deg = 0.0;         // NaN: no previous frame, a gap, or no measurement
};

class Detection {
 public:
  explicit Detection(const sim::Scenario& scenario);

  // A pivot pulse the ground commanded (executed on board as far as it knows).
  void AddExpectedPulse(const sim::PivotPulse& pulse);
  // A telemetry frame: the detector values for it.
  DetectionValues OnFrame(const FrameRecord& r);
  // Take the telemetered pivot of the next frame as the new anchor.
  void RealignPivot() { realign_ = true; }
  // The pivot the ground expects at t (deg; NaN before the first frame).
  double ExpectedPivotDeg(double t) const;

 private:
  double pivot_max_deg_;
  double frame_s_;
  bool anchored_ = false, realign_ = false;
  double t_anchor_ = 0.0, pivot_anchor_deg_ = 0.0;
  double done_deg_ = 0.0;  // pivot change of the pulses over since the anchor
  std::vector<sim::PivotPulse> pulses_;  // not yet over at the latest frame
  bool have_prev_ = false;
  FrameRecord prev_{};
};

// Default yellow of es_jump (deg) for a scenario: 6·√2·σ_es, at least 0.01 deg.
double DefaultEarthSensorJumpDeg(const sim::Scenario& scenario);

}  // namespace tiltops::control
