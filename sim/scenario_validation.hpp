// The range a scenario must keep for the model to mean anything, checked after the loader
// has read and type-checked every field (scripting/scenario_loader calls it).
//
//   orbit                       sim/orbit_checks.hpp, the checks every orbit route shares:
//                               a 41164 … 43164 km (the reference, Eqs. 1–8, and the filter
//                               take the orbit rate as the Earth's rate ω0), e ≤ 0.01,
//                               i ≤ 15° (Eqs. 3–4 small-angle; retrograde refused), perigee
//                               above the Earth + 100 km, the slot within 0.05°
//   sensors.telemetry_period_s  0.1 … 600 s
//   control.pitch.update_s, control.torquer.update_s   1 … 3600 s
//   control.pivot.interval_s    60 … 86400 s; control.pivot.lead_s ≤ interval_s
//   control.uplink_delay_s      ≤ 600 s; control.torquer.delay_s ≤ 3600 s
// Every period is bounded below: a run's work grows as duration / period, and a period of
// 1e-9 s is a run that never ends.
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace tiltops::sim {

// One bound of the model's range, as checked (for the docs: `tiltops help scenario`).
struct ModelBound {
  std::string path;      // "orbit.e", "stations[1].frequency_GHz"
  double lo, hi;         // closed: [lo, hi]
  std::string hi_text;   // when hi comes from another field ("control.pivot.interval_s"), else ""
};
// One message per problem: "orbit.a_km must be in [41164, 43164] km (geosynchronous-class), got 1e+30".
// bounds: when given, receives every bound checked (the orbit's too), problem or not.
std::vector<std::string> CheckScenarioBounds(const Scenario& s, std::vector<ModelBound>* bounds = nullptr);
// Throws std::invalid_argument with every problem, one "scenario FILE: ..." line each.
void ValidateScenario(const Scenario& s, const std::string& file);

}  // namespace tiltops::sim
