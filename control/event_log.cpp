#include "control/event_log.hpp"

namespace tiltops::control {

std::string_view ToString(EventKind kind) {
  switch (kind) {
    case EventKind::kInfo: return "info";
    case EventKind::kCommand: return "command";
    case EventKind::kOperator: return "operator";
    case EventKind::kProcedure: return "procedure";
    case EventKind::kCheck: return "check";
    case EventKind::kAlarm: return "alarm";
    case EventKind::kError: return "error";
  }
  return "?";
}

const Event& EventLog::Add(double t, EventKind kind, std::string source, std::string text, int command_id) {
  Event e;
  e.seq = next_seq_++;
  e.t_s = t;
  e.kind = kind;
  e.source = std::move(source);
  e.text = std::move(text);
  e.command_id = command_id;
  events_.push_back(std::move(e));
  return events_.back();
}

const Event* EventLog::Find(long seq) const {
  const long i = seq - first_seq();
  if (i < 0 || i >= static_cast<long>(events_.size())) return nullptr;
  return &events_[static_cast<size_t>(i)];
}

void EventLog::Retire(long consumed_through) {
  while (events_.size() > retained_ && events_.front().seq <= consumed_through) events_.pop_front();
}

}  // namespace tiltops::control
