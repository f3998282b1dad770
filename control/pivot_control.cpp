#include "control/pivot_control.hpp"

#include <cmath>

namespace tiltops::control {

PivotPairCommand PivotController::Compute(double t, double roll_rad, double yaw_rad, double pivot_rad,
                                          const ReferenceModel& reference, double tau_s) const {
  PivotPairCommand c;
  c.tau_s = std::isnan(tau_s) ? tau_s_ : tau_s;
  c.gap_s = gap_s_;
  c.roll_now_rad = roll_rad;
  // Natural roll at t + L: the momentum tilt (a, b) turns by −ω0 L in the orbit frame.
  const double a = roll_rad + pivot_rad, b = -yaw_rad;
  const double wl = omega0_ * lead_s_;
  const double a_lead = a * std::cos(wl) + b * std::sin(wl);
  c.roll_predicted_rad = a_lead - pivot_rad;
  c.roll_target_rad = reference.PaperAt(t + lead_s_).roll_rad;
  // A pivot change Δγ moves the roll by −Δγ (Eq. 27 with h_g ≈ h).
  c.delta_rad = c.roll_predicted_rad - c.roll_target_rad;
  c.rate_rad_s = c.delta_rad / (2.0 * c.tau_s);  // Eq. 37 when L = 0
  return c;
}

double PivotController::IdealPivot(double t, const ReferenceModel& reference) const {
  const auto [ref, rate] = reference.PaperAndRateAt(t);
  return rate.yaw_rad / omega0_ - ref.roll_rad;
}

PivotPairCommand PivotController::Predict(double t, double interval_s, const ReferenceModel& reference,
                                          double tau_s) const {
  PivotPairCommand c;
  c.tau_s = std::isnan(tau_s) ? tau_s_ : tau_s;
  c.gap_s = gap_s_;
  c.roll_target_rad = reference.PaperAt(t + lead_s_).roll_rad;
  c.roll_now_rad = reference.PaperAt(t + lead_s_ - interval_s).roll_rad;
  c.roll_predicted_rad = c.roll_now_rad;
  c.delta_rad = IdealPivot(t + lead_s_, reference) - IdealPivot(t + lead_s_ - interval_s, reference);
  c.rate_rad_s = c.delta_rad / (2.0 * c.tau_s);
  return c;
}

}  // namespace tiltops::control
