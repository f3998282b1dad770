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
  const double var = std::max({0.0, s.sensors.earth_sensor_noise_var_rad2, s.estimator.R_diag[1]});
  return std::max(6.0 * deg(std::sqrt(var)) / std::sqrt(static_cast<double>(kInnovationFrames)), 0.001);
}

Detection::Detection(const sim::Scenario& s)
    : pivot_max_deg_(deg(s.spacecraft.pivot_max_rad)) {}

void Detection::AddExpectedPulse(const sim::PivotPulse& pulse) {
  if (pulse.t_end > pulse.t_start && pulse.rate_rad_s != 0.0) pulses_.push_back(pulse);
}

double Detection::ExpectedPivotDeg(double t) const {
  if (!anchored_) return kNaN;
  double g = pivot_anchor_deg_ + done_deg_;
  for (const sim::PivotPulse& p : pulses_) g += Overlap(p, t_anchor_, t);
  return std::clamp(g, -pivot_max_deg_, pivot_max_deg_);
}

DetectionValues Detection::OnFrame(const FrameRecord& r, double roll_innovation_rad, double pitch_innovation_rad) {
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
  if (!std::isfinite(roll_innovation_rad) || !std::isfinite(pitch_innovation_rad)) {
    innovations_.clear();  // the window restarts with the next frame that has data
    return v;
  }
  innovations_.emplace_back(roll_innovation_rad, pitch_innovation_rad);
  if (innovations_.size() > static_cast<size_t>(kInnovationFrames)) innovations_.pop_front();
  if (innovations_.size() == static_cast<size_t>(kInnovationFrames)) {
    // Summed afresh (15 terms): a running sum would drift by rounding over a long run.
    double roll = 0.0, pitch = 0.0;
    for (const auto& [a, b] : innovations_) {
      roll += a;
      pitch += b;
    }
    const double n = static_cast<double>(kInnovationFrames);
    v.es_jump_deg = deg(std::max(std::abs(roll), std::abs(pitch)) / n);
  }
  return v;
}

}  // namespace tiltops::control
