// Yaw pointing by the skewed magnetic torquer (paper Eq. 32 and the text around it).
//   ψ_error = ψ_ref − ψ̂ decides the polarity. The dipole is switched on t_d after |ψ_error|
//   exceeds the threshold, and stays on until t_d after ψ_error changes sign (damping);
//   t_d is half the nutation period. Evaluated every update interval (16 s).
// Polarity: p = +1 gives T = (M cos β Bz, M sin β Bz, 0) (Eq. 18), whose y part tilts the
// momentum toward +o2 and so drives ψ down; a positive error (ψ below its reference)
// therefore needs p = −1.
#pragma once

#include <cmath>
#include <limits>

namespace tiltops::control {

class TorquerController {
 public:
  TorquerController(double threshold_rad, double delay_s) : threshold_(threshold_rad), delay_(delay_s) {}

  // Returns the polarity to hold from t on.
  int Update(double t, double yaw_error_rad);
  int polarity() const { return polarity_; }
  // Forget timers (after a hold or a manual polarity): start again from `polarity`.
  void Reset(int polarity);
  double threshold_rad() const { return threshold_; }
  double delay_s() const { return delay_; }
  // Seconds until a pending switch happens (NaN if none pending), for the schedule view.
  double pending_since() const { return std::isnan(exceed_since_) ? change_since_ : exceed_since_; }

 private:
  double threshold_, delay_;
  int polarity_ = 0;
  int on_sign_ = 0;  // sign of the error when the dipole was switched on
  double exceed_since_ = std::numeric_limits<double>::quiet_NaN();
  double change_since_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace tiltops::control
