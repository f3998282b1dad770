// The procedure's member of summary.json (procedure_summary.hpp).
#include "scripting/procedure_summary.hpp"

#include <cmath>
#include <string_view>


namespace tiltops::scripting {
namespace {

std::string_view ToString(StepStatus::State s) {
  switch (s) {
    case StepStatus::State::kPending: return "pending";
    case StepStatus::State::kRunning: return "running";
    case StepStatus::State::kPassed: return "passed";
    case StepStatus::State::kFailed: return "failed";
  }
  return "?";
}

std::string_view ToString(StopKind k) {
  switch (k) {
    case StopKind::kNone: return "none";
    case StopKind::kError: return "error";
    case StopKind::kCheck: return "check";
    case StopKind::kAborted: return "aborted";
  }
  return "?";
}

using Json = nlohmann::ordered_json;

// v rounded to `decimals`, null when not finite (the rounding summary.json uses everywhere).
Json Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale + 0.0;
}

// A string, or null when empty.
Json TextOrNull(const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); }

}  // namespace

Json ProcedureSummaryOf(const EngineState& e) {
  if (!e.started) return nullptr;
  Json steps = Json::array();
  for (const StepStatus& s : e.steps) {
    steps.push_back(Json{{"name", s.name},
                         {"state", ToString(s.state)},
                         {"t_start_s", Fixed(s.t_start_s, 3)},
                         {"t_end_s", Fixed(s.t_end_s, 3)},
                         {"message", s.message}});
  }
  return Json{{"name", e.name},
              {"path", e.path},
              {"state", ToString(e.state)},
              {"stop", ToString(e.stop_kind)},
              {"error", TextOrNull(e.error)},
              {"traceback", TextOrNull(e.traceback)},
              {"line", e.current_line},
              {"commands_sent", e.commands_sent},
              {"checks", Json{{"passed", e.checks_passed}, {"failed", e.checks_failed}}},
              {"verdict", ProcedureOutcome(e.state, e.checks_failed)},  // issue 29: "finished, 1 check(s) failed"
              {"steps", steps},
              {"prompts", e.prompts_log}};
}


}  // namespace tiltops::scripting
