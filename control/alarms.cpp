#include "control/alarms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace tiltops::control {

std::string AlarmText(LimitId id, AlarmLevel level, double value, double limit) {
  const LimitDef& d = LimitDefinitions()[id];
  const std::string lvl(ToString(level));
  switch (id) {
    case kLimRollErr:
    case kLimPitchErr:
    case kLimYawErr:
      return fmt::format("{} {:+.3f} deg beyond {} {:.3f} deg", d.what, value, lvl, limit);
    case kLimPivot:
      return fmt::format("pivot {:+.2f} deg beyond {} {:.2f} deg", value, lvl, limit);
    case kLimWheel:
      return fmt::format("wheel momentum {:.2f} N·m·s from the end of its range ({} below {:.2f})", value, lvl, limit);
    case kLimNis:
      return fmt::format("estimator innovations too large (mean NIS {:.1f} over 60 s, expected 3; {} {:.3g})", value,
                         lvl, limit);
    case kLimTlmAge:
      return fmt::format("telemetry {:.0f} s old ({} beyond {:.0f} s)", value, lvl, limit);
    case kLimSchedule:
      if (value >= 0.0) return fmt::format("pivot schedule runs dry in {:.0f} min ({})", value / 60.0, lvl);
      return fmt::format("pivot schedule dry for {:.0f} min, 0 upcoming ({})", -value / 60.0, lvl);
    case kLimBeamErr:
      return fmt::format("beam centre {:.1f} km from the target ({} beyond {:.1f} km)", value, lvl, limit);
    case kLimEirpLoss:
      return fmt::format("EIRP loss {:.2f} dB at the target ({} beyond {:.2f} dB)", value, lvl, limit);
    case kLimPolErr:
      return fmt::format("polarization error {:.3f} deg at the target ({} beyond {:.3f} deg)", value, lvl, limit);
    case kLimPivotDisagree:
      return fmt::format("pivot {:.4f} deg off the commanded ({} beyond {:.4f} deg)", value, lvl, limit);
    case kLimEarthSensorJump:
      return fmt::format("Earth sensor {:.3f} deg off what the dynamics predict over 30 s ({} beyond {:.3f} deg)", value,
                         lvl, limit);
    case kLimEarthSensorAge:
      return fmt::format("Earth sensor: no roll or pitch for {:.0f} s, the filter has the wheel speed only ({} beyond "
                         "{:.0f} s)", value, lvl, limit);
    case kLimTorquerDisagree:
      return fmt::format("torquer current flag off the commanded polarity for {:.0f} s ({} beyond {:.0f} s)", value,
                         lvl, limit);
    case kLimitCount: break;
  }
  return fmt::format("{} {} ({} {})", d.what, value, lvl, limit);
}

const Alarm& AlarmBoard::RaiseEvent(double t, std::string key, std::string text, std::string procedure) {
  Alarm a;
  a.id = next_id_++;
  a.t_raised = t;
  a.key = std::move(key);
  a.text = std::move(text);
  if (!procedure.empty()) a.text += " → procedure " + procedure;
  a.procedure = std::move(procedure);
  a.active = false;
  a.level = AlarmLevel::kRed;
  a.raised = 1;
  AlarmCount& c = counts_[a.key];
  ++c.raised;
  ++c.red;
  alarms_.push_back(std::move(a));
  return alarms_.back();
}

std::vector<Alarm>::iterator AlarmBoard::FindLimit(LimitId id) {
  if (!on_board_[id]) return alarms_.end();
  return std::find_if(alarms_.begin(), alarms_.end(), [id](const Alarm& a) { return a.limit_id == id; });
}

AlarmLevel AlarmLevelOfText(std::string_view text) {
  const auto word = [&](std::string_view w) {
    for (size_t at = text.find(w); at != std::string_view::npos; at = text.find(w, at + 1)) {
      const bool start = at == 0 || std::isalpha(static_cast<unsigned char>(text[at - 1])) == 0;
      const size_t end = at + w.size();
      const bool stop = end >= text.size() || std::isalpha(static_cast<unsigned char>(text[end])) == 0;
      if (start && stop) return true;
    }
    return false;
  };
  return word("yellow") && !word("red") ? AlarmLevel::kYellow : AlarmLevel::kRed;
}

AlarmChange AlarmBoard::Evaluate(double t, LimitId id, double value, const Limits& limits, bool watched) {
  values_[static_cast<size_t>(id)] = value;
  watched_[static_cast<size_t>(id)] = watched;
  if (!watched) value = std::numeric_limits<double>::quiet_NaN();
  auto it = FindLimit(id);
  if (it == alarms_.end() && std::isnan(value)) return {};
  const AlarmLevel now = (it != alarms_.end() && it->active) ? it->level : AlarmLevel::kNone;
  const AlarmLevel level = limits.Classify(id, value, now);
  if (it != alarms_.end() && it->active && !std::isnan(value) && value != it->value) {
    // The text says what holds now ("telemetry 600 s old"), not what held at the onset.
    it->text = AlarmText(id, it->level, value, it->limit);
    if (!it->procedure.empty()) it->text += " → procedure " + it->procedure;
  }
  if (it != alarms_.end()) it->value = value;
  if (level == now) return {};
  if (level == AlarmLevel::kNone) {  // cleared
    it->active = false;
    AlarmChange change{AlarmChange::Kind::kCleared, "cleared: " + it->text};
    if (it->acknowledged) {
      alarms_.erase(it);
      on_board_[id] = false;
    }
    return change;
  }
  if (level < now) {  // red back to yellow: still active, nothing new to tell
    it->level = level;
    return {};
  }
  // A new onset, a return after clearing, or yellow → red: raised (again).
  if (it == alarms_.end()) {
    alarms_.push_back(Alarm{});
    it = std::prev(alarms_.end());
    it->id = next_id_++;
    it->key = std::string(LimitDefinitions()[id].alarm_key);
    it->limit_id = id;
    on_board_[id] = true;
  }
  const double limit = limits.ThresholdOf(id, level);
  it->t_raised = t;
  it->active = true;
  it->acknowledged = false;
  it->level = level;
  it->onset_value = value;
  it->value = value;
  it->limit = limit;
  it->text = AlarmText(id, level, value, limit);
  it->procedure = std::string(LimitDefinitions()[id].procedure);
  if (!it->procedure.empty()) it->text += " → procedure " + it->procedure;
  ++it->raised;
  AlarmCount& c = counts_[it->key];
  ++c.raised;
  if (level == AlarmLevel::kRed) ++c.red;
  return {AlarmChange::Kind::kRaised, it->text};
}

int AlarmBoard::Acknowledge() {
  int n = 0;
  for (Alarm& a : alarms_) {
    if (!a.acknowledged) {
      a.acknowledged = true;
      ++n;
    }
  }
  std::erase_if(alarms_, [](const Alarm& a) { return a.acknowledged && !a.active; });
  Reindex();
  return n;
}

bool AlarmBoard::Acknowledge(int id) {
  const auto it = std::find_if(alarms_.begin(), alarms_.end(), [id](const Alarm& a) { return a.id == id; });
  if (it == alarms_.end() || it->acknowledged) return false;
  it->acknowledged = true;
  if (!it->active) alarms_.erase(it);
  Reindex();
  return true;
}

void AlarmBoard::Reindex() {
  on_board_.fill(false);
  for (const Alarm& a : alarms_) {
    if (a.limit_id >= 0) on_board_[static_cast<size_t>(a.limit_id)] = true;
  }
}

int AlarmBoard::unacknowledged() const {
  return static_cast<int>(std::count_if(alarms_.begin(), alarms_.end(), [](const Alarm& a) { return !a.acknowledged; }));
}

int AlarmBoard::active() const {
  return static_cast<int>(std::count_if(alarms_.begin(), alarms_.end(), [](const Alarm& a) { return a.active; }));
}

int AlarmBoard::raised_total() const {
  int n = 0;
  for (const auto& [key, c] : counts_) n += c.raised;
  return n;
}

}  // namespace tiltops::control
