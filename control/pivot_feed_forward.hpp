// The continuous pivot feed-forward (control.pivot.mode = "continuous", issue 12).
//   Every update Δ the ground loop sends one pivot-rate pulse that runs from its arrival
//   (t + d, d the uplink delay) to the next update (t + Δ) and ends on the ideal profile:
//     γ̇ = (γ*(t + Δ) − γ(t + d)) / (Δ − d),   γ*(t) = ψ̇_ref(t)/ω0 − φ_ref(t)
//   (PivotController::IdealPivot). With the pivot on the profile and d = 0 this is the
//   secant rate (γ*(t + Δ) − γ*(t))/Δ; measuring γ (telemetered) instead of assuming it
//   removes any initial offset at the first update and keeps rounding from accumulating.
//   There is no roll feedback: the roll follows its reference only as well as the yaw does
//   (the torquer's job), which is the trade against the pairs' Eq. 37 closed loop.
#pragma once

#include "control/pivot_control.hpp"
#include "control/reference.hpp"

namespace tiltops::control {

struct PivotFeedForwardStep {
  double delta_rad = 0.0;    // pivot change over the pulse
  double rate_rad_s = 0.0;   // γ̇ of the pulse
  double duration_s = 0.0;   // Δ − d
  double target_rad = 0.0;   // γ*(t + Δ)
};

// The pulse sent at t_send, with the pivot at pivot_rad when it arrives. Requires
// update_s > delay_s (the scenario schema checks it).
PivotFeedForwardStep CalcPivotFeedForward(double t_send, double update_s, double delay_s, double pivot_rad,
                                          const PivotController& pivot, const ReferenceModel& reference);

// The open-loop plan of the same pulse, the pivot assumed on its profile at t_send + d.
PivotFeedForwardStep PredictPivotFeedForward(double t_send, double update_s, double delay_s,
                                             const PivotController& pivot, const ReferenceModel& reference);

}  // namespace tiltops::control
