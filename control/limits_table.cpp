#include "control/limits_table.hpp"

#include <cmath>

#include <fmt/format.h>

#include "control/session.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::control {
namespace {

bool WatchedFromSettle(LimitId id) {
  switch (id) {
    case kLimRollErr:
    case kLimPitchErr:
    case kLimYawErr:
    case kLimBeamErr:
    case kLimEirpLoss:
    case kLimPolErr:
    case kLimEarthSensorJump: return true;
    default: return false;
  }
}

}  // namespace

std::string LimitValueText(double v, const std::string& unit) {
  if (std::isnan(v)) return "—";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  const std::string n = std::abs(v) >= 1000.0 ? fmt::format("{:.0f}", v) : fmt::format("{:.3f}", v);
  return unit.empty() ? n : n + " " + unit;
}

std::vector<LimitRow> LimitTable(const Session& s) {
  std::vector<LimitRow> rows;
  const Limits& limits = s.limits();
  const AlarmBoard& board = s.alarm_board();
  for (int i = 0; i < kLimitCount; ++i) {
    const auto id = static_cast<LimitId>(i);
    const LimitDef& d = LimitDefinitions()[static_cast<size_t>(i)];
    LimitRow r;
    r.id = id;
    r.name = std::string(d.name);
    r.unit = std::string(d.unit);
    r.what = std::string(d.what);
    r.below = d.below;
    r.yellow = limits.at(id).yellow;
    r.red = limits.at(id).red;
    r.value = board.value_of(id);
    if (WatchedFromSettle(id)) {
      r.watched_from_s = limits.settle_s();
      r.watched = s.time() >= limits.settle_s();
      r.watch_note = "from " + util::FormatClock(limits.settle_s());
    } else if (id == kLimSchedule) {
      r.watched = !std::isnan(r.value);
      r.watch_note = "while a plan schedules the pivot";
    } else if (id == kLimNis) {
      r.watch_note = "once 30 frames with Earth-sensor data";
    } else {
      r.watch_note = "from the first frame";
    }
    r.value_level = limits.Classify(id, r.value, AlarmLevel::kNone);
    for (const Alarm& a : board.alarms()) {
      if (a.limit_id != i) continue;
      r.alarm = a.level;
      r.active = a.active;
      r.acknowledged = a.acknowledged;
      r.alarm_id = a.id;
    }
    if (!r.watched) {
      r.state = "not watched";
    } else if (r.alarm != AlarmLevel::kNone) {
      const std::string level = r.alarm == AlarmLevel::kRed ? "RED" : "yellow";
      r.state = fmt::format("{} {}{}", level, r.active ? "active" : "cleared", r.acknowledged ? "" : ", unacknowledged");
    } else if (std::isnan(r.value)) {
      r.state = "no value yet";
    } else {
      r.state = "ok";
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string LimitTableText(const std::vector<LimitRow>& rows, std::optional<LimitId> only) {
  std::string out = fmt::format("{:<16} {:>13} {:>13} {:<32} {:>13}  {}\n", "limit", "yellow", "red", "watched", "value",
                                "state");
  for (const LimitRow& r : rows) {
    if (only && r.id != *only) continue;
    const std::string watched = r.watched ? r.watch_note : "not yet: " + r.watch_note;
    std::string yellow = std::isnan(r.yellow) ? "off" : LimitValueText(r.yellow, r.unit);
    std::string red = std::isnan(r.red) ? "off" : LimitValueText(r.red, r.unit);
    if (r.below) {
      yellow = "< " + yellow;
      red = "< " + red;
    }
    out += fmt::format("{:<16} {:>13} {:>13} {:<32} {:>13}  {}\n", r.name, yellow, red, watched,
                       LimitValueText(r.value, r.unit), r.state);
  }
  return out;
}

}  // namespace tiltops::control
