#include "control/detection.hpp"

#include <algorithm>
#include <cmath>

#include "sim/units.hpp"

namespace tiltops::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Pivot change (deg) of `p` over [a, b].
double Overlap(const sim::PivotPulse& p, double a, double b) {
  const double lo = std::max(p.t_start, a), hi = std::min(p.t_end, b);
  return hi > lo ? deg(p.rate_rad_s) * (hi - lo) : 0.0;
}

}  // namespace

double DefaultEarthSensorJumpDeg(const sim::Scenario& s) {
  const double sigma_deg = deg(std::sqrt(std::max(0.0, s.sensors.earth_sensor_noise_var_rad2)));
  return std::max(6.0 * std::sqrt(2.0) * sigma_deg, 0.01);
}

Detection::Detection(const sim::Scenario& s)
    : pivot_max_deg_(deg(s.spacecraft.pivot_max_rad)), frame_s_(s.sensors.telemetry_period_s) {}

void Detection::AddExpectedPulse(const sim::PivotPulse& pulse) {
  if (pulse.t_end > pulse.t_start && pulse.rate_rad_s != 0.0) pulses_.push_back(pulse);
}

double Detection::ExpectedPivotDeg(double t) const {
  if (!anchored_) return kNaN;
  double g = pivot_anchor_deg_ + done_deg_;
  for (const sim::PivotPulse& p : pulses_) g += Overlap(p, t_anchor_, t);
  return std::clamp(g, -pivot_max_deg_, pivot_max_deg_);
}

DetectionValues Detection::OnFrame(const FrameRecord& r) {
  const double t = r[kChT];
  if (!anchored_ || realign_) {
    anchored_ = true;
    realign_ = false;
    t_anchor_ = t;
    pivot_anchor_deg_ = r[kChPivot];
    done_deg_ = 0.0;
    // What is still to run of a pulse counts from the anchor on.
  }
  DetectionValues v;
  v.pivot_disagree_deg = std::abs(r[kChPivot] - ExpectedPivotDeg(t));
  // Fold the pulses that are over into the running sum: the list stays short however long the run.
  for (auto it = pulses_.begin(); it != pulses_.end();) {
    if (it->t_end <= t) {
      done_deg_ += Overlap(*it, t_anchor_, it->t_end);
      it = pulses_.erase(it);
    } else {
      ++it;
    }
  }
  v.es_jump_deg = kNaN;
  if (have_prev_ && t - prev_[kChT] <= 1.5 * frame_s_) {
    const double roll = (r[kChRollMeas] - prev_[kChRollMeas]) - (r[kChRollEst] - prev_[kChRollEst]);
    const double pitch = (r[kChPitchMeas] - prev_[kChPitchMeas]) - (r[kChPitchEst] - prev_[kChPitchEst]);
    if (std::isfinite(roll) && std::isfinite(pitch)) v.es_jump_deg = std::max(std::abs(roll), std::abs(pitch));
  }
  prev_ = r;
  have_prev_ = true;
  return v;
}

}  // namespace tiltops::control
