// Pitch pointing by wheel speed (paper Eqs. 19–21).
//   Eq. 19 onboard:  ḣ = Kp (θ + Kd θ̇)
//   Eq. 20 ground:   ḣ_ref = −Kp (θ_ref + Kd θ̇_ref)
//   Eq. 21 total:    ḣ + ḣ_ref = Kp [θ − θ_ref + Kd (θ̇ − θ̇_ref)]
// The ground uplinks θ_ref = −Δθ (Eq. 6) and θ̇_ref every update interval (20 s); the
// spacecraft holds them (zero-order hold). The value sent is the reference at the middle
// of the hold interval, which halves the hold's tracking error at no cost.
#pragma once

#include "control/reference.hpp"

namespace tiltops::control {

struct PitchReferenceCommand {
  double ref_rad = 0.0;
  double rate_rad_s = 0.0;
};

class PitchController {
 public:
  explicit PitchController(double update_s) : update_s_(update_s) {}
  PitchReferenceCommand Compute(double t, const ReferenceModel& reference, double bias_rad) const;
  // The instant whose reference (and rate) Compute(t) tracks: the middle of the hold.
  double ReferenceTime(double t) const { return t + 0.5 * update_s_; }
  double update_s() const { return update_s_; }

 private:
  double update_s_;
};

}  // namespace tiltops::control
