// The ground loop's pivot schedule (Session members): pulse pairs every interval_s planned
// six hours ahead (control.pivot.mode = "pairs", Eqs. 30/37, rates computed when sent), or
// the continuous feed-forward, one rate pulse per update_s planned one update ahead
// (mode = "continuous", control/pivot_feed_forward.hpp); off while a plan schedules them.
#include <algorithm>
#include <cmath>

#include "control/pivot_feed_forward.hpp"
#include "control/session.hpp"

namespace tiltops::control {
namespace {

constexpr double kPivotScheduleHorizon_s = 6 * 3600.0;

}  // namespace

double Session::PivotCadence() const {
  const sim::PivotControlParams& p = scenario_.control.pivot;
  return p.mode == sim::PivotMode::kContinuous ? p.update_s : p.interval_s;
}

void Session::TopUpPivotSchedule() {
  if (!scenario_.control.pivot.enabled || !pivot_autoschedule_) return;
  // The continuous feed-forward plans one update ahead (its pulses are computed when sent).
  const bool continuous = scenario_.control.pivot.mode == sim::PivotMode::kContinuous;
  const double horizon = continuous ? PivotCadence() : kPivotScheduleHorizon_s;
  while (next_pivot_slot_ <= t_ + horizon) {
    if (next_pivot_slot_ >= t_) {
      CommandRequest r;
      r.kind = continuous ? CommandKind::kPivotStep : CommandKind::kPivotPair;
      r.source = CommandSource::kGroundLoop;
      r.origin = "ground loop";
      r.t_tag = next_pivot_slot_;
      r.closed_loop = true;
      Submit(r);
    }
    next_pivot_slot_ += PivotCadence();
  }
}

void Session::SetPivotAutoschedule(bool on, CommandSource source, const std::string& origin) {
  if (on == pivot_autoschedule_) return;
  pivot_autoschedule_ = on;
  Log(source == CommandSource::kOperator ? EventKind::kOperator : EventKind::kProcedure, origin,
      on ? "ground loop schedules the pivot pairs" : "ground loop pivot schedule off (pairs come from a plan)");
  if (!on) {
    last_pivot_pair_t_ = std::max(last_pivot_pair_t_, t_);  // the plan takes over from now
    for (const Command* c : queue_.Upcoming()) {
      if (c->source == CommandSource::kGroundLoop && AxisOf(c->kind) == Axis::kPivot &&
          c->state == CommandState::kPlanned) {
        Transition(*queue_.Find(c->id), CommandState::kCancelled, "superseded by " + origin);
      }
    }
  } else {
    // Resume on the scenario's cadence from now.
    const double interval = PivotCadence();
    const double first = scenario_.control.pivot.first_s;
    next_pivot_slot_ = first + std::ceil(std::max(0.0, t_ - first) / interval) * interval;
  }
}

}  // namespace tiltops::control
