// Everything that happens in a session, in order: command transitions, operator actions,
// procedure events, checks, alarms. Nothing is dropped from the record: the recorder streams
// every event to events.csv as it is logged and the journal writes it to its `events` table.
// Memory keeps only the newest events (kRetained, about two weeks of the daily plan), so a
// long console session does not grow with its length (issue 10); the console pages back past
// them from the journal (Journal::EventsBefore).
#pragma once

#include <cstddef>
#include <deque>
#include <string>

namespace tiltops::control {

enum class EventKind { kInfo, kCommand, kOperator, kProcedure, kCheck, kAlarm, kError };
std::string_view ToString(EventKind kind);

struct Event {
  long seq = 0;
  double t_s = 0.0;
  EventKind kind = EventKind::kInfo;
  std::string source;   // "ground_loop", "operator", a procedure's name, "session"
  std::string text;
  int command_id = 0;   // 0 when not about a command
};

class EventLog {
 public:
  // How many of the newest events memory keeps at least (≈ 1 MB).
  static constexpr size_t kRetained = 4096;

  explicit EventLog(size_t retained = kRetained) : retained_(retained) {}

  const Event& Add(double t, EventKind kind, std::string source, std::string text, int command_id = 0);
  // Every event ever logged: the last one's seq (seqs run 1, 2, ...).
  size_t size() const { return static_cast<size_t>(next_seq_ - 1); }
  // The events memory holds, oldest first: seqs first_seq() .. size().
  const std::deque<Event>& retained() const { return events_; }
  long first_seq() const { return next_seq_ - static_cast<long>(events_.size()); }
  // The event `seq`, or nullptr when it has left memory (or is not logged yet).
  const Event* Find(long seq) const;
  // Drops the oldest events beyond the newest `retained`, but none after `consumed_through`
  // (the last seq every reader of the whole log, the journal, has taken).
  void Retire(long consumed_through);

 private:
  std::deque<Event> events_;
  long next_seq_ = 1;
  size_t retained_;
};

}  // namespace tiltops::control
