// The journal's instructor record (issue 11): the instructor's lines (what a rewind replays),
// the faults (one row each, rewritten when one is added, begins, ends or is cleared) and
// their events. Operators' views of the journal
// (`tiltops journal`) read the events table, which never holds a fault.
#include <sqlite3.h>

#include <cmath>
#include <stdexcept>

#include "control/journal.hpp"
#include "control/session.hpp"

namespace tiltops::control {

void Journal::WriteFaults(const Session& session) {
  const auto& lines = session.instructor_inputs();
  if (instructor_inputs_done_ < lines.size() && insert_instructor_input_ == nullptr) {
    insert_instructor_input_ = Prepare("INSERT INTO instructor_inputs(seq, t_s, line, after_input) VALUES(?, ?, ?, ?)");
  }
  for (; instructor_inputs_done_ < lines.size(); ++instructor_inputs_done_) {
    const Session::InstructorInput& in = lines[instructor_inputs_done_];
    sqlite3_stmt* s = insert_instructor_input_;
    sqlite3_bind_int64(s, 1, static_cast<sqlite3_int64>(instructor_inputs_done_ + 1));
    sqlite3_bind_double(s, 2, in.t_s);
    sqlite3_bind_text(s, 3, in.line.data(), static_cast<int>(in.line.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(s, 4, static_cast<sqlite3_int64>(in.after_inputs));
    if (sqlite3_step(s) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db_));
    sqlite3_reset(s);
  }
  const auto& events = session.fault_events();
  if (fault_events_done_ == events.size()) return;
  if (insert_fault_event_ == nullptr) {
    insert_fault_event_ = Prepare("INSERT INTO fault_events(seq, t_s, fault_id, text) VALUES(?, ?, ?, ?)");
    upsert_fault_ = Prepare(
        "INSERT OR REPLACE INTO faults(id, kind, text, origin, start_t_s, end_t_s, cleared) "
        "VALUES(?, ?, ?, ?, ?, ?, ?)");
  }
  sqlite3_stmt* insert = insert_fault_event_;
  for (; fault_events_done_ < events.size(); ++fault_events_done_) {
    const sim::FaultEvent& e = events[fault_events_done_];
    sqlite3_bind_int64(insert, 1, static_cast<sqlite3_int64>(fault_events_done_ + 1));
    sqlite3_bind_double(insert, 2, e.t_s);
    sqlite3_bind_int(insert, 3, e.id);
    sqlite3_bind_text(insert, 4, e.text.data(), static_cast<int>(e.text.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db_));
    sqlite3_reset(insert);
  }
  sqlite3_stmt* upsert = upsert_fault_;
  for (const sim::FaultStatus& f : session.faults()) {
    const std::string_view kind = sim::ToString(f.kind);
    sqlite3_bind_int(upsert, 1, f.id);
    sqlite3_bind_text(upsert, 2, kind.data(), static_cast<int>(kind.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(upsert, 3, f.text.data(), static_cast<int>(f.text.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(upsert, 4, f.origin.data(), static_cast<int>(f.origin.size()), SQLITE_TRANSIENT);
    sqlite3_bind_double(upsert, 5, f.start);
    if (std::isfinite(f.end)) sqlite3_bind_double(upsert, 6, f.end);
    else sqlite3_bind_null(upsert, 6);  // open-ended
    sqlite3_bind_int(upsert, 7, f.cleared ? 1 : 0);
    if (sqlite3_step(upsert) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db_));
    sqlite3_reset(upsert);
  }
}

}  // namespace tiltops::control
