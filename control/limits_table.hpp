// Every limit as the operator lists it (issue 28: `limit`, `limit list`, `limit NAME`, the
// console's Limits view): its levels, from when it is watched, its alarm's state and the
// value it was last given, whether watched or not (a pointing error before settle_s).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/limits.hpp"

namespace tiltops::control {

class Session;

struct LimitRow {
  LimitId id = kLimRollErr;
  std::string name, unit, what;
  bool below = false;
  double yellow = 0.0, red = 0.0;  // NaN: that level off
  double watched_from_s = 0.0;     // settle_s for the pointing, service and es_jump; else 0
  bool watched = true;             // watched now
  std::string watch_note;          // "from 2d00:00:00", "while a plan schedules the pivot"
  double value = 0.0;              // the latest value (NaN: none yet)
  AlarmLevel value_level = AlarmLevel::kNone;  // where that value is against the levels
  AlarmLevel alarm = AlarmLevel::kNone;        // its alarm on the board (none: no alarm)
  bool active = false, acknowledged = false;
  int alarm_id = 0;
  std::string state;               // "ok", "RED active", "yellow cleared, unacknowledged", "not watched", "no value"
};

std::vector<LimitRow> LimitTable(const Session& session);
// The table as text (a header, then one line per limit); `only`: that limit alone.
// Times in the clock format.
std::string LimitTableText(const std::vector<LimitRow>& rows, std::optional<LimitId> only = std::nullopt);
// A value with its unit and the table's decimals ("0.452 deg", "—" for NaN).
std::string LimitValueText(double v, const std::string& unit);

}  // namespace tiltops::control
