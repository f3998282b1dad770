#include "control/pitch_control.hpp"

namespace tiltops::control {

PitchReferenceCommand PitchController::Compute(double t, const ReferenceModel& reference,
                                               double bias_rad) const {
  const ReferenceSample r = reference.At(t + 0.5 * update_s_);
  return {r.paper.pitch_rad + bias_rad, r.paper_rate.pitch_rad};
}

}  // namespace tiltops::control
