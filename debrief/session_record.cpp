#include "debrief/session_record.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>

#include "persistence/journal.hpp"
#include "persistence/journal_reader.hpp"
#include "util/time_grammar.hpp"
#include "util/input_file.hpp"

namespace tiltops::debrief {
namespace {

namespace fs = std::filesystem;

// The journal versions a debrief reads: 3 (no service columns in its telemetry) and this one.
constexpr int kOldestSchema = 3;

std::string Text(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}
// A REAL column: NaN for NULL or a value that is not a number (a hostile journal's text).
double Real(sqlite3_stmt* s, int i) {
  const int type = sqlite3_column_type(s, i);
  if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) return NAN;
  const double v = sqlite3_column_double(s, i);
  return std::isfinite(v) ? v : NAN;
}
int Int(sqlite3_stmt* s, int i) {
  const sqlite3_int64 v = sqlite3_column_int64(s, i);
  return v < -1000000000 || v > 1000000000 ? 0 : static_cast<int>(v);
}

class Rows {
 public:
  Rows(persistence::JournalReader& db, std::string table) : db_(db), table_(std::move(table)) {}
  // Runs `sql`, calling `row` for each result row; at most kMaxRows.
  void Each(const char* sql, const std::function<void(sqlite3_stmt*)>& row) {
    persistence::JournalReader::Stmt s = db_.Prepare(sql);
    if (!s) db_.Fail("empty statement");
    long n = 0;
    while (db_.Step(s.get())) {
      if (++n > kMaxRows) db_.Fail(fmt::format("the {} table has more than {} rows", table_, kMaxRows));
      row(s.get());
    }
  }

 private:
  persistence::JournalReader& db_;
  std::string table_;
};

}  // namespace

SessionRecord ReadSessionRecord(const std::string& run_dir) {
  const std::string what = "debrief " + util::QuoteForMessage(run_dir);
  if (run_dir.empty()) throw std::invalid_argument("debrief: needs a run folder");
  std::error_code ec;
  if (!fs::exists(run_dir, ec)) throw std::invalid_argument(what + ": no such run folder");
  util::CheckInputDirectory(run_dir, "debrief run folder");  // a file, a FIFO, a NUL in the name
  SessionRecord r;
  r.dir = run_dir;
  r.db_path = (fs::path(run_dir) / "session.db").string();
  if (!fs::exists(fs::symlink_status(r.db_path, ec))) {
    throw std::invalid_argument(what + ": no session.db: not a run folder with a session journal (a run made "
                                       "with --no-journal has none)");
  }
  persistence::JournalReader db(r.db_path, what + ": session.db is not a readable tiltops journal");
  r.schema_version = db.SchemaVersion();
  if (r.schema_version < kOldestSchema || r.schema_version > persistence::kJournalSchemaVersion) {
    db.Fail(fmt::format("journal schema version {}, this tiltops debriefs versions {} to {}", r.schema_version,
                        kOldestSchema, persistence::kJournalSchemaVersion));
  }
  r.has_service = r.schema_version >= 4;
  Rows(db, "run").Each("SELECT key, value FROM run", [&](sqlite3_stmt* s) { r.run[Text(s, 0)] = Text(s, 1); });
  if (auto it = r.run.find("flushed_t_s"); it != r.run.end()) {
    try {
      size_t used = 0;
      const double v = std::stod(it->second, &used);
      if (used == it->second.size() && std::isfinite(v) && v >= 0.0) r.end_s = v;
    } catch (const std::exception&) {
    }
  }
  Rows(db, "faults").Each("SELECT id, kind, text, origin, start_t_s, end_t_s, cleared FROM faults ORDER BY id",
                          [&](sqlite3_stmt* s) {
                            r.faults.push_back({Int(s, 0), Text(s, 1), Text(s, 2), Text(s, 3), Real(s, 4), Real(s, 5),
                                                Int(s, 6) != 0});
                          });
  if (static_cast<long>(r.faults.size()) > kMaxFaults) {
    db.Fail(fmt::format("the faults table has {} faults, more than a debrief reads ({})", r.faults.size(), kMaxFaults));
  }
  Rows(db, "fault_events").Each("SELECT t_s, fault_id, text FROM fault_events ORDER BY seq", [&](sqlite3_stmt* s) {
    r.fault_events.push_back({Real(s, 0), Int(s, 1), Text(s, 2)});
  });
  Rows(db, "instructor_inputs").Each("SELECT t_s, line FROM instructor_inputs ORDER BY seq", [&](sqlite3_stmt* s) {
    r.instructor_inputs.push_back({Real(s, 0), "instructor", Text(s, 1)});
  });
  Rows(db, "inputs").Each("SELECT t_s, line FROM inputs ORDER BY seq", [&](sqlite3_stmt* s) {
    r.operator_inputs.push_back({Real(s, 0), "operator", Text(s, 1)});
  });
  Rows(db, "events").Each(
      // A procedure's own errors too ("procedure finished, 1 check(s) failed", a failed step):
      // the events of kind 'error' from a source that logged procedure events.
      "SELECT t_s, kind, source, text FROM events WHERE kind IN ('alarm', 'procedure') OR (kind = 'error' AND "
      "source IN (SELECT source FROM events WHERE kind = 'procedure')) ORDER BY seq",
      [&](sqlite3_stmt* s) {
        (Text(s, 1) == "alarm" ? r.alarms : r.procedure_events).push_back({Real(s, 0), Text(s, 2), Text(s, 3)});
      });
  Rows(db, "checks").Each("SELECT t_s, procedure, text, passed, fatal FROM checks ORDER BY seq", [&](sqlite3_stmt* s) {
    r.checks.push_back({Real(s, 0), Text(s, 1), Text(s, 2), Int(s, 3) != 0, Int(s, 4) != 0});
  });
  Rows(db, "commands").Each(
      "SELECT id, kind, source, origin, state, t_created, t_executed FROM commands WHERE source != 'ground_loop' "
      "ORDER BY id",
      [&](sqlite3_stmt* s) {
        r.commands.push_back({Int(s, 0), Text(s, 1), Text(s, 2), Text(s, 3), Text(s, 4), Real(s, 5), Real(s, 6)});
      });
  const char* tlm = r.has_service
                        ? "SELECT t_s, roll_err_deg, pitch_err_deg, yaw_err_deg, eirp_loss_est_dB, stations_down "
                          "FROM telemetry ORDER BY t_s"
                        : "SELECT t_s, roll_err_deg, pitch_err_deg, yaw_err_deg FROM telemetry ORDER BY t_s";
  Rows(db, "telemetry").Each(tlm, [&](sqlite3_stmt* s) {
    TelemetryRecord t;
    t.t_s = Real(s, 0);
    if (std::isnan(t.t_s)) return;  // a row without a time places nothing
    t.roll_err = Real(s, 1);
    t.pitch_err = Real(s, 2);
    t.yaw_err = Real(s, 3);
    if (r.has_service) {
      t.eirp_loss_dB = Real(s, 4);
      t.stations_down = Real(s, 5);
    }
    r.telemetry.push_back(t);
  });
  return r;
}

}  // namespace tiltops::debrief
