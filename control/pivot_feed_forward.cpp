#include "control/pivot_feed_forward.hpp"

#include "util/demand.hpp"

namespace tiltops::control {

PivotFeedForwardStep CalcPivotFeedForward(double t_send, double update_s, double delay_s, double pivot_rad,
                                          const PivotController& pivot, const ReferenceModel& reference) {
  TILTOPS_DEMAND(update_s > delay_s);
  PivotFeedForwardStep s;
  s.target_rad = pivot.IdealPivot(t_send + update_s, reference);
  s.delta_rad = s.target_rad - pivot_rad;
  s.duration_s = update_s - delay_s;
  s.rate_rad_s = s.delta_rad / s.duration_s;
  return s;
}

PivotFeedForwardStep PredictPivotFeedForward(double t_send, double update_s, double delay_s,
                                             const PivotController& pivot, const ReferenceModel& reference) {
  return CalcPivotFeedForward(t_send, update_s, delay_s, pivot.IdealPivot(t_send + delay_s, reference), pivot,
                              reference);
}

}  // namespace tiltops::control
