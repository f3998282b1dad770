// The alarms an operator acknowledges: one per limit (control/limits.hpp), raised when its
// value goes beyond the yellow or the red level, with the value at onset and the value
// now. An alarm that clears and comes back, or goes from yellow to red, is raised again
// (logged and counted each time: a latched alarm must never hide a new violation). It
// stays on the board until it is acknowledged and has cleared.
#pragma once

#include <array>
#include <limits>
#include <string_view>
#include <map>
#include <string>
#include <vector>

#include "control/limits.hpp"

namespace tiltops::control {

struct Alarm {
  int id = 0;
  double t_raised = 0.0;   // the latest onset
  std::string key;         // "pivot_limit", "wheel_range", "ekf_divergence", "yaw_err", ...
  std::string text;        // as raised, then with the latest value while active (an age grows)
  bool active = true;      // the condition still holds
  bool acknowledged = false;
  AlarmLevel level = AlarmLevel::kYellow;  // now (the highest while it was active, once cleared)
  double onset_value = 0.0;  // the value when it was (last) raised, in the limit's unit
  double value = 0.0;        // the latest value
  double limit = 0.0;        // the level it went beyond
  int raised = 0;            // how often it has been raised
  std::string procedure;     // the suggested recovery procedure (procedures/NAME.lua), or empty
  int limit_id = -1;         // the LimitId it is about; -1 for an alarm about an event
};

// What an update did, for the session's event log.
struct AlarmChange {
  enum class Kind { kNone, kRaised, kCleared } kind = Kind::kNone;
  std::string text;
};

struct AlarmCount {
  int raised = 0;  // every onset and every escalation to red
  int red = 0;     // of which to red
};

class AlarmBoard {
 public:
  // The limit `id` at time t with `value`: raises, escalates or clears its alarm. Not
  // `watched` (the pointing before settle_s): the value is only remembered (value_of).
  AlarmChange Evaluate(double t, LimitId id, double value, const Limits& limits, bool watched = true);
  // The latest value given for limit `id` (watched or not), NaN before the first.
  double value_of(LimitId id) const { return values_[static_cast<size_t>(id)]; }
  // Whether limit `id` was last evaluated watched.
  bool watched(LimitId id) const { return watched_[static_cast<size_t>(id)]; }
  // An alarm about an event rather than a limit (an operator's command rejected when it was
  // sent): raised once, red, not active (nothing to clear), to be acknowledged.
  const Alarm& RaiseEvent(double t, std::string key, std::string text, std::string procedure = {});
  // Acknowledges every alarm; drops those that have cleared. Returns how many.
  int Acknowledge();
  // Acknowledges the alarm `id` (dropped when it has cleared): false when no unacknowledged
  // alarm has that id.
  bool Acknowledge(int id);
  const std::vector<Alarm>& alarms() const { return alarms_; }
  int unacknowledged() const;
  int active() const;
  int raised_total() const;
  const std::map<std::string, AlarmCount>& counts() const { return counts_; }

 private:
  // The alarm of limit `id` on the board, or end(). Evaluate runs for every limit at every
  // frame: most limits have no alarm, which on_board_ tells without a search.
  std::vector<Alarm>::iterator FindLimit(LimitId id);
  std::vector<Alarm> alarms_;
  void Reindex();  // on_board_ after alarms were dropped
  std::array<bool, kLimitCount> on_board_{};
  std::array<double, kLimitCount> values_ = NaNs();
  std::array<bool, kLimitCount> watched_{};
  static std::array<double, kLimitCount> NaNs() {
    std::array<double, kLimitCount> a;
    a.fill(std::numeric_limits<double>::quiet_NaN());
    return a;
  }
  std::map<std::string, AlarmCount> counts_;
  int next_id_ = 1;
};

// The text of an alarm raised at `level` with `value` ("yaw estimate − reference +0.452
// deg beyond red 0.400 deg"); an alarm with a suggested procedure ends "→ procedure NAME".
std::string AlarmText(LimitId id, AlarmLevel level, double value, double limit);
// The level an alarm text of the log names (AlarmText writes it: "beyond yellow", "(red"):
// kYellow when it names yellow and not red, else kRed (an event's alarm is red).
AlarmLevel AlarmLevelOfText(std::string_view text);

}  // namespace tiltops::control
