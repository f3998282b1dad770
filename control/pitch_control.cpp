#include "control/pitch_control.hpp"

namespace tiltops::control {

PitchReferenceCommand PitchController::Compute(double t, const ReferenceModel& reference,
                                               double bias_rad) const {
  const auto [ref, rate] = reference.PaperAndRateAt(ReferenceTime(t));
  return {ref.pitch_rad + bias_rad, rate.pitch_rad};
}

}  // namespace tiltops::control
