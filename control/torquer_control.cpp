#include "control/torquer_control.hpp"

namespace tiltops::control {
namespace {
int Sign(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void TorquerController::Reset(int polarity) {
  polarity_ = polarity;
  on_sign_ = -polarity;
  exceed_since_ = kNaN;
  change_since_ = kNaN;
}

int TorquerController::Update(double t, double e) {
  if (polarity_ == 0) {
    if (std::abs(e) > threshold_) {
      if (std::isnan(exceed_since_)) exceed_since_ = t;
      if (t - exceed_since_ >= delay_) {
        on_sign_ = Sign(e);
        polarity_ = -on_sign_;
        exceed_since_ = kNaN;
      }
    } else {
      exceed_since_ = kNaN;
    }
    return polarity_;
  }
  // Off t_d after the error has changed sign (the paper's damping), or after it has come
  // back inside half the threshold: a body-fixed torque held on forever does not drive
  // the momentum onto its target but circles it (it is a constant torque in the rotating
  // orbit frame), so a sign change need never come.
  if (Sign(e) == -on_sign_ || std::abs(e) < 0.5 * threshold_) {
    if (std::isnan(change_since_)) change_since_ = t;
    if (t - change_since_ >= delay_) {
      polarity_ = 0;
      change_since_ = kNaN;
      // Already beyond the threshold on the other side: the switch-on delay starts now.
      if (std::abs(e) > threshold_) exceed_since_ = t;
    }
  } else {
    change_since_ = kNaN;
  }
  return polarity_;
}

}  // namespace tiltops::control
