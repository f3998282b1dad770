// The journal's instructor record (issue 11): the instructor's lines (what a rewind replays),
// the faults (one row each, rewritten when one is added, begins, ends or is cleared) and
// their events. Operators' views of the journal
// (`tiltops journal`) read the events table, which never holds a fault.
#include <cmath>
#include <cstdint>
#include <string>

#include "persistence/journal.hpp"
#include "control/session.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down

void Journal::WriteFaults(const Session& session) {
  const auto& lines = session.instructor_inputs();
  if (instructor_inputs_done_ < lines.size() && insert_instructor_input_ == nullptr) {
    insert_instructor_input_ = Prepare("INSERT INTO instructor_inputs(seq, t_s, line, after_input) VALUES(?, ?, ?, ?)");
  }
  for (; instructor_inputs_done_ < lines.size(); ++instructor_inputs_done_) {
    const Session::InstructorInput& in = lines[instructor_inputs_done_];
    Row& s = Add(insert_instructor_input_);
    s.Int(1, static_cast<std::int64_t>(instructor_inputs_done_ + 1));
    s.Double(2, in.t_s);
    s.Text(3, std::string(in.line));
    s.Int(4, static_cast<std::int64_t>(in.after_inputs));
  }
  const auto& events = session.fault_events();
  if (fault_events_done_ == events.size()) return;
  if (insert_fault_event_ == nullptr) {
    insert_fault_event_ = Prepare("INSERT INTO fault_events(seq, t_s, fault_id, text) VALUES(?, ?, ?, ?)");
    upsert_fault_ = Prepare(
        "INSERT OR REPLACE INTO faults(id, kind, text, origin, start_t_s, end_t_s, cleared) "
        "VALUES(?, ?, ?, ?, ?, ?, ?)");
  }
  for (; fault_events_done_ < events.size(); ++fault_events_done_) {
    Row& insert = Add(insert_fault_event_);
    const sim::FaultEvent& e = events[fault_events_done_];
    insert.Int(1, static_cast<std::int64_t>(fault_events_done_ + 1));
    insert.Double(2, e.t_s);
    insert.Int(3, e.id);
    insert.Text(4, std::string(e.text));
  }
  for (const sim::FaultStatus& f : session.faults()) {
    Row& upsert = Add(upsert_fault_);
    const std::string_view kind = sim::ToString(f.kind);
    upsert.Int(1, f.id);
    upsert.Text(2, std::string(kind));
    upsert.Text(3, std::string(f.text));
    upsert.Text(4, std::string(f.origin));
    upsert.Double(5, f.start);
    if (std::isfinite(f.end)) upsert.Double(6, f.end);
    else upsert.Null(6);  // open-ended
    upsert.Int(7, f.cleared ? 1 : 0);
  }
}

}  // namespace tiltops::persistence
