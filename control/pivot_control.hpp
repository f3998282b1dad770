// Roll pointing by the pivoted momentum wheel (paper Eqs. 22–31, 37).
//   Two pivot-rate pulses of duration τ separated by half a nutation period leave a roll
//   offset 2 M_p τ / h_g (Eq. 27, M_p = −h γ̇) and no nutation (Eq. 28). With h_g ≈ h:
//   Eq. 37  γ̇ = (φ̂_c − φ_ref) / (2τ),  Eq. 31  γ = γ(0) + 2 ∫₀^τ γ̇ dt.
// With a lead L > 0 the pair aims at the reference L seconds ahead, and at where the roll
// will have drifted by then: between pairs the momentum vector is fixed in inertial space,
// so its tilt from the orbit normal, (a, b) = (φ + γ, −ψ) in (o1, o2), turns at −ω0 in the
// orbit frame (the roll/yaw orbital coupling). L = 0 is Eq. 37 exactly.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "control/reference.hpp"

namespace tiltops::control {

struct PivotPairCommand {
  double rate_rad_s = 0.0;   // γ̇ of both pulses
  double tau_s = 0.0;        // pulse duration
  double gap_s = 0.0;        // start-to-start separation: half a nutation period
  double delta_rad = 0.0;    // pivot change 2 γ̇ τ
  double roll_now_rad = 0.0, roll_target_rad = 0.0, roll_predicted_rad = 0.0;
};

class PivotController {
 public:
  PivotController(double tau_s, double lead_s, double half_nutation_s, double omega0)
      : tau_s_(tau_s), lead_s_(lead_s), gap_s_(half_nutation_s), omega0_(omega0) {}

  // From the roll and yaw (estimated or true) and the pivot angle at time t, for pulses
  // of duration tau_s (the scenario's τ when NaN).
  PivotPairCommand Compute(double t, double roll_rad, double yaw_rad, double pivot_rad,
                           const ReferenceModel& reference, double tau_s = kNaNTau) const;
  // The open-loop prediction used when planning. With the yaw on its reference the
  // momentum sits on the Earth's axis and the pivot that keeps the body on its roll
  // reference is γ*(t) = ψ̇_ref(t)/ω0 − φ_ref(t); a pair at t moves the pivot by what γ*
  // changes over the interval it serves, [t + L − interval, t + L].
  PivotPairCommand Predict(double t, double interval_s, const ReferenceModel& reference,
                           double tau_s = kNaNTau) const;
  // γ*(t) above, rad.
  double IdealPivot(double t, const ReferenceModel& reference) const;
  static constexpr double kNaNTau = std::numeric_limits<double>::quiet_NaN();

  double tau_s() const { return tau_s_; }
  double gap_s() const { return gap_s_; }
  double lead_s() const { return lead_s_; }

 private:
  double tau_s_, lead_s_, gap_s_, omega0_;
};

}  // namespace tiltops::control
