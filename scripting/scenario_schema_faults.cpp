// The scenario's scheduled faults (issue 11; the model is sim/faults.hpp):
//   faults = { { at = "6h", kind = "pivot_stuck", duration = "2h" },
//              { at = "1d", kind = "earth_sensor_bias", axis = "roll", value_deg = 0.1 }, ... }
// `at` and `duration` in the one time grammar (util/time_grammar.hpp) or seconds; no
// duration: until the end of the run (or an instructor's `:fault clear`). Each kind takes
// the parameters of its row in sim::FaultKinds() and no others.
#include "scripting/scenario_schema.hpp"

#include <string>
#include <vector>

#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::scripting::scenario {
namespace {

// A time in the one grammar ("6h", "1d06:00:00") or a number of seconds, >= 0.
std::optional<double> ReadTime(Reader& r, std::string_view key, bool required) {
  r.DescribeField(key, "time", "s, or \"90\", \"15m\", \"6h\", \"1d06:00:00\"", required);
  const Value* v = r.Get(key);
  if (v == nullptr) {
    if (required) r.Missing(key, "a time such as \"90\", \"15m\", \"6h\" or \"1d06:00:00\"");
    return std::nullopt;
  }
  std::string why;
  std::optional<double> seconds;
  if (v->kind == Value::Kind::kString) {
    seconds = TryParseDuration(v->string, why);
  } else if (v->kind == Value::Kind::kNumber) {
    seconds = util::TryCheckDuration(v->number, why);  // the text form's range: [0, 3650 d]
  } else {
    why = "expected seconds or a string";
  }
  if (!seconds) r.Invalid(key, *v, "a time >= 0 such as \"90\", \"15m\", \"6h\" or \"1d06:00:00\"", why);
  return seconds;
}

std::vector<std::string> KindNames() {
  std::vector<std::string> names;
  for (const sim::FaultKindInfo& k : sim::FaultKinds()) names.emplace_back(k.name);
  return names;
}

void ReadFault(Checker& checker, const Value& item, const std::string& path, std::vector<sim::FaultSpec>& out) {
  if (item.kind != Value::Kind::kTable) {
    checker.Error(path + " must be a table { at = ..., kind = ..., ... }, got " + Describe(item), item.origin);
    return;
  }
  Reader r(checker, item.table.get(), path, item.origin);
  const std::size_t before = checker.count();
  sim::FaultSpec f;
  const std::optional<double> at = ReadTime(r, "at", true);
  const std::optional<double> duration = ReadTime(r, "duration", false);
  if (duration && *duration == 0.0) r.Invalid("duration", *r.Get("duration"), "a duration > 0", "it is zero (leave it out for an open-ended fault)");
  const std::optional<std::string> kind = r.Choice("kind", KindNames());
  f.at_s = at.value_or(0.0);
  f.duration_s = duration.value_or(0.0);
  if (kind) {
    f.kind = *sim::FaultKindFromName(*kind);
    switch (sim::InfoOf(f.kind).param) {
      case sim::FaultParam::kNone: break;
      case sim::FaultParam::kAxisValueDeg: {
        if (const auto axis = r.Choice("axis", {"roll", "pitch"})) f.axis = *axis == "roll" ? sim::FaultAxis::kRoll : sim::FaultAxis::kPitch;
        f.value = rad(*r.Number("value_deg", kDeg).In(-10.0, 10.0, true, true));
        break;
      }
      case sim::FaultParam::kBody: {
        if (const auto body = r.Choice("body", {"sun", "moon"})) f.body = *body == "sun" ? sim::FaultBody::kSun : sim::FaultBody::kMoon;
        const double peak = f.body == sim::FaultBody::kSun ? sim::kSunIntrusionPeak_deg : sim::kMoonIntrusionPeak_deg;
        f.value = rad(*r.NumberOr("value_deg", peak, kDeg, "0.3 (sun), 0.1 (moon)").In(0.0, 5.0, false, true));
        break;
      }
      case sim::FaultParam::kFactor: {
        Num n = r.Number("factor", "a multiplier");
        if (f.kind == sim::FaultKind::kWheelTorqueDegradation) n.In(0.0, 1.0, true, true);
        else if (f.kind == sim::FaultKind::kEarthSensorNoise) n.In(0.0, 1000.0, false, true);
        else n.In(-1000.0, 1000.0, true, true);
        f.value = *n;
        break;
      }
      case sim::FaultParam::kDelay_s: f.value = *r.Number("delay_s", "s").In(0.0, 3600.0, false, true); break;
      case sim::FaultParam::kRate_deg_s: {
        Num n = r.Number("rate_deg_s", "deg/s").In(-1.0, 1.0, true, true);
        n.Require(*n != 0.0, "must be non-zero");
        f.value = rad(*n);
        break;
      }
    }
  }
  r.Finish();
  // The model's own checks (sim::ValidateFault) must agree with the schema's: report any
  // the schema let through rather than fail later at the start of the run.
  if (checker.count() == before) {
    if (const std::string why = sim::ValidateFault(f, path); !why.empty()) checker.Error(why, item.origin);
    out.push_back(f);
  }
}

}  // namespace

void ReadFaults(Reader& top, std::vector<sim::FaultSpec>& faults) {
  top.DescribeField("faults", "list of tables", "", false);
  const Value* list = top.Get("faults");
  if (list == nullptr) return;
  if (list->kind != Value::Kind::kTable || !list->table->fields.empty()) {
    top.WrongType("faults", *list, "a list of fault tables { { at = \"6h\", kind = \"pivot_stuck\" }, ... }");
    return;
  }
  for (std::size_t i = 0; i < list->table->items.size(); ++i) {
    ReadFault(*top.checker(), list->table->items[i], "faults[" + std::to_string(i + 1) + "]", faults);
  }
  // Issue 28: the same fault twice over the same time is refused (control/session_faults.cpp
  // refuses it live).
  for (std::size_t i = 0; i < faults.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const sim::FaultSpec &a = faults[j], &b = faults[i];
      if (sim::DescribeFault(a) != sim::DescribeFault(b) || !(a.at_s < b.end_s() && b.at_s < a.end_s())) continue;
      top.Invalid("faults", *list, "faults that do not repeat one another",
                  "faults[" + std::to_string(i + 1) + "] (" + sim::DescribeFault(b) + ") overlaps the same fault faults[" +
                      std::to_string(j + 1) + "]");
    }
  }
}

}  // namespace tiltops::scripting::scenario
