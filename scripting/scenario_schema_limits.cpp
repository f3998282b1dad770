// The scenario's alarm limits (issue 9): limits = { NAME = { yellow = V, red = V } }
// (control/limits.hpp); false or "off" switches a level off.
#include "scripting/scenario_schema.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "control/limits.hpp"

namespace tiltops::scripting::scenario {

// limits = { NAME = { yellow = V, red = V } } (control/limits.hpp); false or "off" switches a level off.
void ReadLimits(Reader& top, std::vector<sim::LimitSetting>& limits) {
  Reader r = top.Sub("limits", /*required=*/false);
  const auto level = [](Reader& l, std::string_view key) -> std::optional<double> {
    const Value* v = l.Get(key);
    if (v == nullptr) return std::nullopt;
    if ((v->kind == Value::Kind::kBoolean && !v->boolean) || (v->kind == Value::Kind::kString && v->string == "off")) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const Num n = l.NumberOr(key, 0.0, "the limit's unit", "the limit's default");  // reports anything else
    return n.ok ? std::optional<double>(*n) : std::nullopt;
  };
  for (const control::LimitDef& d : control::LimitDefinitions()) {
    Reader l = r.Sub(d.name, /*required=*/false);
    if (!l.present()) continue;
    limits.push_back({std::string(d.name), level(l, "yellow"), level(l, "red")});
    l.Finish();
  }
  r.Finish();
}

// The rules between a limit's levels, against the defaults the scenario does not change.
void CheckLimits(Checker& checker, const sim::Scenario& s) {
  try {
    (void)control::Limits(s);
  } catch (const std::invalid_argument& e) {
    checker.Error(std::string("limits: ") + e.what());
  }
}


}  // namespace tiltops::scripting::scenario
