// control.pivot.mode = "pairs" (default) | "continuous", and control.pivot.update_s, the
// cadence of the continuous feed-forward (control/pivot_feed_forward.hpp). Both optional,
// so every scenario written before them keeps its meaning.
#include "scripting/scenario_schema.hpp"

namespace tiltops::scripting::scenario {

void ReadPivotMode(Reader& p, sim::ControlParams& control) {
  sim::PivotControlParams& pivot = control.pivot;
  p.DescribeField("mode", "one of \"pairs\", \"continuous\"", "", false, "\"pairs\"");
  if (p.Get("mode") != nullptr) {
    const std::optional<std::string> mode = p.Choice("mode", {"pairs", "continuous"});
    if (mode) pivot.mode = *mode == "continuous" ? sim::PivotMode::kContinuous : sim::PivotMode::kPairs;
  }
  Num update = p.NumberOr("update_s", pivot.update_s, "s").Positive();
  // Each pulse ends before the next update is sent, or the pivot would still be busy: the
  // pulse runs from the uplink's arrival to the next update.
  update.Require(pivot.mode != sim::PivotMode::kContinuous || *update > control.uplink_delay_s,
                 "must be > control.uplink_delay_s = " + FormatNumber(control.uplink_delay_s) +
                     " (each pulse ends before the next update is sent)");
  if (update.ok) pivot.update_s = *update;
}

}  // namespace tiltops::scripting::scenario
