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
  e.seq = static_cast<long>(events_.size()) + 1;
  e.t_s = t;
  e.kind = kind;
  e.source = std::move(source);
  e.text = std::move(text);
  e.command_id = command_id;
  events_.push_back(std::move(e));
  return events_.back();
}

}  // namespace tiltops::control
