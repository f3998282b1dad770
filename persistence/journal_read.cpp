// Reading the journal back (issue 11): the commands and events that left the session's
// memory, for the console's history, log and their searches, which page past what a session
// keeps (two days of commands, EventLog::kRetained events).
#include <sqlite3.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>

#include "persistence/journal.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down
namespace {

double Real(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? kNaN : sqlite3_column_double(s, i);
}
std::string Text(sqlite3_stmt* s, int i) {
  const unsigned char* p = sqlite3_column_text(s, i);
  return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p));
}

// The enum whose name is `text` (as ToString writes it), else `fallback`.
template <typename E, int N>
E Named(const std::string& text, const E (&values)[N], E fallback) {
  for (E v : values) {
    if (ToString(v) == text) return v;
  }
  return fallback;
}

constexpr CommandSource kSources[] = {CommandSource::kPlan, CommandSource::kProcedure, CommandSource::kOperator,
                                      CommandSource::kGroundLoop};
constexpr CommandState kStates[] = {CommandState::kPlanned,  CommandState::kArmed,     CommandState::kSent,
                                    CommandState::kExecuted, CommandState::kCancelled, CommandState::kRejected};
constexpr EventKind kEventKinds[] = {EventKind::kInfo,      EventKind::kCommand, EventKind::kOperator,
                                     EventKind::kProcedure, EventKind::kCheck,   EventKind::kAlarm,
                                     EventKind::kError};
constexpr VerificationState kVerifications[] = {VerificationState::kNone, VerificationState::kPending,
                                                VerificationState::kVerified, VerificationState::kFailed};

}  // namespace

std::vector<Journal::RetiredCommand> Journal::RetiredCommands(int before_id, size_t limit) const {
  worker_.Wait();  // what was handed over is in the database
  std::vector<RetiredCommand> out;
  // Retired and not yet handed to the database (journal.cpp writes them a batch at a time).
  for (auto it = retiring_.rbegin(); it != retiring_.rend() && out.size() < limit; ++it) {
    if (it->id < before_id && !it->is_routine()) out.push_back({*it, DescribeArgs(*it)});
  }
  if (db_ == nullptr || out.size() >= limit) return out;
  // The database holds what retired before the last flush: ids below the pending ones.
  const int below = retiring_.empty() ? before_id : std::min(before_id, retiring_.front().id);
  sqlite3_stmt* raw = nullptr;
  const char* kSql =
      "SELECT id, kind, source, origin, t_tag, state, t_created, t_armed, t_sent, t_executed, t_closed, planned, "
      "final_value, why, reason, verification, t_verified, verification_reason, args FROM commands "
      "WHERE id < ?1 AND NOT (kind = ?3 AND state = ?4) ORDER BY id DESC LIMIT ?2";  // ?3, ?4: is_routine()
  if (sqlite3_prepare_v2(db_, kSql, -1, &raw, nullptr) != SQLITE_OK) {
    throw std::runtime_error("journal " + path_ + ": " + sqlite3_errmsg(db_));
  }
  const std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> s(raw, sqlite3_finalize);
  sqlite3_bind_int(raw, 1, below);
  const size_t want = limit - out.size();
  sqlite3_bind_int64(raw, 2, want > static_cast<size_t>(std::numeric_limits<sqlite3_int64>::max())
                                 ? -1
                                 : static_cast<sqlite3_int64>(want));
  const std::string_view routine_kind = ToString(CommandKind::kPitchReference);
  const std::string_view executed = ToString(CommandState::kExecuted);
  sqlite3_bind_text(raw, 3, routine_kind.data(), static_cast<int>(routine_kind.size()), SQLITE_STATIC);
  sqlite3_bind_text(raw, 4, executed.data(), static_cast<int>(executed.size()), SQLITE_STATIC);
  while (sqlite3_step(raw) == SQLITE_ROW) {
    Command c;
    c.id = sqlite3_column_int(raw, 0);
    const std::optional<CommandKind> kind = ParseCommandKind(Text(raw, 1));
    if (!kind) continue;  // a kind this tiltops does not know: not shown
    c.kind = *kind;
    c.source = Named(Text(raw, 2), kSources, CommandSource::kGroundLoop);
    c.origin = Text(raw, 3);
    c.t_tag = Real(raw, 4);
    c.state = Named(Text(raw, 5), kStates, CommandState::kExecuted);
    c.t_created = Real(raw, 6);
    c.t_armed = Real(raw, 7);
    c.t_sent = Real(raw, 8);
    c.t_executed = Real(raw, 9);
    c.t_closed = Real(raw, 10);
    c.planned = Real(raw, 11);
    c.final_value = Real(raw, 12);
    c.why = Text(raw, 13);
    c.reason = Text(raw, 14);
    c.verification = Named(Text(raw, 15), kVerifications, VerificationState::kNone);
    c.t_verified = Real(raw, 16);
    c.verification_reason = Text(raw, 17);
    out.push_back({std::move(c), Text(raw, 18)});
  }
  return out;
}

std::vector<Event> Journal::EventsBefore(long before_seq, size_t limit) const {
  worker_.Wait();  // what was handed over is in the database
  std::vector<Event> out;
  if (db_ == nullptr || limit == 0 || before_seq <= 1) return out;
  sqlite3_stmt* raw = nullptr;
  const char* kSql =
      "SELECT seq, t_s, kind, source, text, command_id FROM "
      "(SELECT * FROM events WHERE seq < ?1 ORDER BY seq DESC LIMIT ?2) ORDER BY seq";
  if (sqlite3_prepare_v2(db_, kSql, -1, &raw, nullptr) != SQLITE_OK) {
    throw std::runtime_error("journal " + path_ + ": " + sqlite3_errmsg(db_));
  }
  const std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> s(raw, sqlite3_finalize);
  sqlite3_bind_int64(raw, 1, before_seq);
  sqlite3_bind_int64(raw, 2, limit > static_cast<size_t>(std::numeric_limits<sqlite3_int64>::max())
                                 ? -1
                                 : static_cast<sqlite3_int64>(limit));
  while (sqlite3_step(raw) == SQLITE_ROW) {
    Event e;
    e.seq = static_cast<long>(sqlite3_column_int64(raw, 0));
    e.t_s = Real(raw, 1);
    e.kind = Named(Text(raw, 2), kEventKinds, EventKind::kInfo);
    e.source = Text(raw, 3);
    e.text = Text(raw, 4);
    e.command_id = sqlite3_column_type(raw, 5) == SQLITE_NULL ? 0 : sqlite3_column_int(raw, 5);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace tiltops::persistence
