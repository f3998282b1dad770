// The alarms an operator acknowledges: one per limit (control/limits.hpp), raised when its
// value goes beyond the yellow or the red level, with the value at onset and the value
// now. An alarm that clears and comes back, or goes from yellow to red, is raised again
// (logged and counted each time: a latched alarm must never hide a new violation). It
// stays on the board until it is acknowledged and has cleared.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "control/limits.hpp"

namespace tiltops::control {

struct Alarm {
  int id = 0;
  double t_raised = 0.0;   // the latest onset
  std::string key;         // "pivot_limit", "wheel_range", "ekf_divergence", "yaw_err", ...
  std::string text;        // as raised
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
  // The limit `id` at time t with `value`: raises, escalates or clears its alarm.
  AlarmChange Evaluate(double t, LimitId id, double value, const Limits& limits);
  // An alarm about an event rather than a limit (an operator's command rejected when it was
  // sent): raised once, red, not active (nothing to clear), to be acknowledged.
  const Alarm& RaiseEvent(double t, std::string key, std::string text, std::string procedure = {});
  // Acknowledges every alarm; drops those that have cleared. Returns how many.
  int Acknowledge();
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
  std::array<bool, kLimitCount> on_board_{};
  std::map<std::string, AlarmCount> counts_;
  int next_id_ = 1;
};

// The text of an alarm raised at `level` with `value` ("yaw estimate − reference +0.452
// deg beyond red 0.400 deg"); an alarm with a suggested procedure ends "→ procedure NAME".
std::string AlarmText(LimitId id, AlarmLevel level, double value, double limit);

}  // namespace tiltops::control
