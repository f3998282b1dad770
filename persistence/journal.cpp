#include "persistence/journal.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "control/session.hpp"
#include "util/cores.hpp"
#include "util/input_file.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down
namespace {

// The decimated telemetry: what an operator's log needs (estimates, references, the
// operator's errors, actuators, filter consistency), never truth.
constexpr Channel kJournalChannels[] = {
    kChRollEst, kChPitchEst, kChYawEst, kChRollRef, kChPitchRef, kChYawRef,
    kChRollEstErr, kChPitchEstErr, kChYawEstErr, kChHEst, kChPivot, kChTorquer, kChNis};

constexpr const char* kSchema = R"sql(
CREATE TABLE run(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE inputs(seq INTEGER PRIMARY KEY, t_s REAL NOT NULL, line TEXT NOT NULL);
CREATE TABLE events(seq INTEGER PRIMARY KEY, t_s REAL NOT NULL, kind TEXT NOT NULL,
                    source TEXT NOT NULL, text TEXT NOT NULL, command_id INTEGER);
CREATE TABLE commands(id INTEGER PRIMARY KEY, kind TEXT, source TEXT, origin TEXT,
                      t_tag REAL, state TEXT, t_created REAL, t_armed REAL, t_sent REAL,
                      t_executed REAL, t_closed REAL, planned REAL, final_value REAL,
                      args TEXT, why TEXT, reason TEXT, verification TEXT,
                      t_verified REAL, verification_reason TEXT, orbit TEXT);
CREATE TABLE alarms(id INTEGER PRIMARY KEY, key TEXT, text TEXT, t_raised REAL,
                    active INTEGER, acknowledged INTEGER);
CREATE TABLE checks(seq INTEGER PRIMARY KEY, t_s REAL, procedure TEXT, text TEXT,
                    passed INTEGER, fatal INTEGER);
CREATE TABLE telemetry(t_s REAL PRIMARY KEY, roll_est_deg REAL, pitch_est_deg REAL,
                       yaw_est_deg REAL, roll_ref_deg REAL, pitch_ref_deg REAL,
                       yaw_ref_deg REAL, roll_err_deg REAL, pitch_err_deg REAL,
                       yaw_err_deg REAL, h_est_Nms REAL, pivot_deg REAL, torquer REAL,
                       nis REAL);
CREATE TABLE faults(id INTEGER PRIMARY KEY, kind TEXT NOT NULL, text TEXT NOT NULL,
                    origin TEXT NOT NULL, start_t_s REAL, end_t_s REAL, cleared INTEGER);
CREATE TABLE fault_events(seq INTEGER PRIMARY KEY, t_s REAL NOT NULL, fault_id INTEGER,
                          text TEXT NOT NULL);
CREATE TABLE instructor_inputs(seq INTEGER PRIMARY KEY, t_s REAL NOT NULL, line TEXT NOT NULL,
                               after_input INTEGER NOT NULL);
CREATE INDEX events_by_command ON events(command_id) WHERE command_id > 0;
CREATE VIEW transitions AS
  SELECT seq, t_s, command_id, text FROM events WHERE kind = 'command' AND command_id > 0;
)sql";

void BindText(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

}  // namespace

void ConfigureSqlite() {
  static const bool configured = [] {
    // SQLITE_MISUSE once SQLite has started: then it keeps its defaults, which are correct.
    return sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0) == SQLITE_OK;
  }();
  (void)configured;
}

std::string HashText(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

Journal::Journal(const std::string& path, const JournalRunInfo& info, bool threaded)
    : path_(path), worker_("tiltops-journal", 4, [this](Batch& batch) { Execute(batch); }, /*keep_written=*/1) {
  ConfigureSqlite();
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, ec);
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(fmt::format("journal {}: cannot create: {}", path, why));
  }
  try {
    // A new file: its creation (the switch to WAL, the schema, the run's facts) is not
    // synced (6 fsyncs on the session's thread, 3–30 ms here), and need not be: a killed
    // process loses nothing the kernel has, and a machine that fails in the run's first
    // milliseconds has no run to keep. From the first flush on, commits are as NORMAL syncs them.
    Exec("PRAGMA synchronous = OFF");
    Exec("PRAGMA journal_mode = WAL");
    Exec(fmt::format("PRAGMA user_version = {}", kJournalSchemaVersion).c_str());
    Exec("BEGIN");
    Exec(kSchema);
    sqlite3_stmt* run = Prepare("INSERT INTO run(key, value) VALUES(?, ?)");
    auto put = [&](const char* key, const std::string& value) {
      sqlite3_bind_text(run, 1, key, -1, SQLITE_STATIC);
      BindText(run, 2, value);
      if (sqlite3_step(run) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db_));
      sqlite3_reset(run);
    };
    put("scenario", info.scenario_name);
    put("scenario_path", info.scenario_path);
    put("scenario_hash", HashText(info.scenario_text));
    put("scenario_text", info.scenario_text);
    put("seed", std::to_string(info.seed));
    put("procedure", info.procedure);
    put("mode", info.mode);
    put("version", info.version);
    put("flushed_t_s", "0");
    if (!info.parent_dir.empty()) {
      put("parent", info.parent_dir);
      put("branch_t_s", fmt::format("{:.3f}", info.branch_t_s));
    }
    // What a branch must give again (scripting/branch_point.cpp reads these back).
    if (!info.inputs.answers.empty()) {
      nlohmann::json answers = nlohmann::json::array();
      for (const auto& [key, value] : info.inputs.answers) answers.push_back({key, value});
      put("answers", answers.dump());
    }
    if (!info.inputs.opm_path.empty()) {
      put("opm_path", info.inputs.opm_path);
      put("opm_hash", HashText(info.opm_text));
      put("opm_text", info.opm_text);
    }
    if (info.inputs.instructor) put("instructor", "1");
    Exec("COMMIT");
    Exec("PRAGMA synchronous = NORMAL");
    insert_event_ = Prepare(
        "INSERT INTO events(seq, t_s, kind, source, text, command_id) VALUES(?, ?, ?, ?, ?, ?)");
    insert_input_ = Prepare("INSERT INTO inputs(seq, t_s, line) VALUES(?, ?, ?)");
    upsert_command_ = Prepare(
        "INSERT OR REPLACE INTO commands(id, kind, source, origin, t_tag, state, t_created, "
        "t_armed, t_sent, t_executed, t_closed, planned, final_value, args, why, reason, "
        "verification, t_verified, verification_reason, orbit) "
        "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    upsert_alarm_ = Prepare(
        "INSERT OR REPLACE INTO alarms(id, key, text, t_raised, active, acknowledged) "
        "VALUES(?, ?, ?, ?, ?, ?)");
    insert_check_ = Prepare(
        "INSERT INTO checks(seq, t_s, procedure, text, passed, fatal) VALUES(?, ?, ?, ?, ?, ?)");
    update_flushed_ = Prepare("UPDATE run SET value = ? WHERE key = 'flushed_t_s'");
    insert_tlm_ = Prepare(
        "INSERT OR REPLACE INTO telemetry VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  } catch (const std::exception& e) {
    for (auto* s : statements_) sqlite3_finalize(s);
    sqlite3_close(db_);
    throw std::runtime_error(fmt::format("journal {}: {}", path, e.what()));
  }
  last_flush_ = std::chrono::steady_clock::now();
  if (threaded && sqlite3_threadsafe() == 1) worker_.Start();
}

bool Journal::SecondCoreFree() { return util::SecondCoreFree() && sqlite3_threadsafe() == 1; }

Journal::~Journal() {
  worker_.Stop();  // after what was handed over is written
  for (auto* s : statements_) sqlite3_finalize(s);
  if (db_) sqlite3_close(db_);
}

void Journal::Exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw std::runtime_error(why);
  }
}

sqlite3_stmt* Journal::Prepare(const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK)
    throw std::runtime_error(sqlite3_errmsg(db_));
  statements_.push_back(s);
  return s;
}

void Journal::OnFrame(const Session& session) {
  const FrameRecord* f = session.latest();
  if (f && (*f)[kChT] >= next_tlm_t_) {
    std::vector<double> row{(*f)[kChT]};
    for (Channel c : kJournalChannels) row.push_back((*f)[c]);
    tlm_pending_.push_back(std::move(row));
    next_tlm_t_ = (std::floor((*f)[kChT] / kTelemetryEvery_s) + 1.0) * kTelemetryEvery_s;
  }
  const auto now = session.wall_lap();
  if (++frames_since_flush_ >= kFlushFrames || std::chrono::duration<double>(now - last_flush_).count() >= kFlushWall_s) {
    Submit(session);  // no wait
  }
}

template <typename C>
void Journal::AddCommand(C&& c) {
  Batch& b = pending_;
  if (b.commands_used == b.commands.size()) {
    b.commands.push_back(std::forward<C>(c));
  } else {
    b.commands[b.commands_used] = std::forward<C>(c);  // a reused batch's strings keep their buffers
  }
  ++b.commands_used;
}

void Journal::WriteCommands(const Session& session) {
  // Every command new since the last flush, every one that was still open then, and every
  // one an event named: the routine pitch updates change state without an event.
  const int last = session.queue().last_id();
  for (int id = last_command_seen_ + 1; id <= last; ++id) touched_commands_.push_back(id);
  last_command_seen_ = last;
  touched_commands_.insert(touched_commands_.end(), open_commands_.begin(), open_commands_.end());
  open_commands_.clear();
  std::sort(touched_commands_.begin(), touched_commands_.end());
  touched_commands_.erase(std::unique(touched_commands_.begin(), touched_commands_.end()),
                          touched_commands_.end());
  // Commands leave memory in bursts (a day's routine updates queue behind an open plan
  // command, then retire together): a batch takes kRetiringPerBatch of them, so that the
  // batches, which are kept for reuse, stay small (Flush writes them all).
  const size_t n = std::min(retiring_.size(), kRetiringPerBatch);
  for (size_t i = 0; i < n; ++i) AddCommand(std::move(retiring_[i]));
  retiring_.erase(retiring_.begin(), retiring_.begin() + static_cast<std::ptrdiff_t>(n));
  for (int id : touched_commands_) {
    const Command* c = session.queue().Find(id);
    if (!c) continue;  // retired: written from retiring_
    // A verification still pending keeps the row open: it changes without an event.
    if (c->is_open() || c->verification == VerificationState::kPending) open_commands_.push_back(id);
    AddCommand(*c);
  }
  touched_commands_.clear();
}

void Journal::CommandRow(const Command& c, Row& s) {
  s.count = 0;
  s.Int(1, c.id);
  s.Text(2, std::string(ToString(c.kind)));
  s.Text(3, std::string(ToString(c.source)));
  s.Text(4, c.origin);
  s.Real(5, c.t_tag);
  s.Text(6, std::string(ToString(c.state)));
  s.Real(7, c.t_created);
  s.Real(8, c.t_armed);
  s.Real(9, c.t_sent);
  s.Real(10, c.t_executed);
  s.Real(11, c.t_closed);
  s.Real(12, c.planned);
  s.Real(13, c.final_value);
  s.Text(14, DescribeArgs(c));
  s.Text(15, c.why);
  s.Text(16, c.reason);
  s.Text(17, std::string(ToString(c.verification)));
  s.Real(18, c.t_verified);
  s.Text(19, c.verification_reason);
  s.Text(20, "K" + std::to_string(c.orbit_knowledge));  // issue 13: the knowledge it was planned with
}

void Journal::Flush(const Session& session) {
  do {
    Submit(session);
  } while (!retiring_.empty());
  worker_.Wait();
}

void Journal::FinalFlush(const Session& session) {
  do {
    Submit(session, /*last=*/retiring_.size() <= kRetiringPerBatch);
  } while (!retiring_.empty());
}

void Journal::Submit(const Session& session, bool last) {
  last_flush_ = std::chrono::steady_clock::now();
  frames_since_flush_ = 0;
  {
    const EventLog& events = session.events();
    for (; events_done_ < events.size(); ++events_done_) {
      // Memory keeps what the journal has not taken (Session::Log retires only below it).
      const Event& e = *events.Find(static_cast<long>(events_done_) + 1);
      Row& s = Add(insert_event_);
      s.Int(1, e.seq);
      s.Double(2, e.t_s);
      s.Text(3, std::string(ToString(e.kind)));
      s.Text(4, e.source);
      s.Text(5, e.text);
      if (e.command_id > 0) s.Int(6, e.command_id);
      else s.Null(6);
      if (e.command_id > 0) touched_commands_.push_back(e.command_id);
    }
    WriteCommands(session);
    const auto& inputs = session.operator_inputs();
    for (; inputs_done_ < inputs.size(); ++inputs_done_) {
      Row& s = Add(insert_input_);
      s.Int(1, static_cast<std::int64_t>(inputs_done_ + 1));
      s.Double(2, inputs[inputs_done_].first);
      s.Text(3, inputs[inputs_done_].second);
    }
    const auto& checks = session.checks();
    for (; checks_done_ < checks.size(); ++checks_done_) {
      const CheckRecord& c = checks[checks_done_];
      Row& s = Add(insert_check_);
      s.Int(1, static_cast<std::int64_t>(checks_done_ + 1));
      s.Double(2, c.t_s);
      s.Text(3, c.procedure);
      s.Text(4, c.text);
      s.Int(5, c.passed ? 1 : 0);
      s.Int(6, c.fatal ? 1 : 0);
    }
    const auto write_alarm = [this](const Alarm& a) {
      Row& s = Add(upsert_alarm_);
      s.Int(1, a.id);
      s.Text(2, a.key);
      s.Text(3, a.text);
      s.Double(4, a.t_raised);
      s.Int(5, a.active ? 1 : 0);
      s.Int(6, a.acknowledged ? 1 : 0);
    };
    std::set<int> on_board;
    for (const Alarm& a : session.alarms()) {
      on_board.insert(a.id);
      auto it = alarm_state_.find(a.id);
      if (it != alarm_state_.end() && it->second.active == a.active && it->second.acknowledged == a.acknowledged &&
          it->second.t_raised == a.t_raised && it->second.text == a.text) {
        continue;
      }
      alarm_state_[a.id] = a;
      write_alarm(a);
    }
    // Dropped from the board since the last flush: acknowledged and cleared.
    for (auto it = alarm_state_.begin(); it != alarm_state_.end();) {
      if (on_board.contains(it->first)) {
        ++it;
        continue;
      }
      Alarm& dropped = it->second;
      dropped.active = false;
      dropped.acknowledged = true;
      write_alarm(dropped);
      it = alarm_state_.erase(it);
    }
    for (const auto& row : tlm_pending_) {
      Row& s = Add(insert_tlm_);
      for (size_t i = 0; i < row.size(); ++i) s.Real(static_cast<int>(i + 1), row[i]);
    }
    tlm_pending_.clear();
    WriteFaults(session);  // issue 11: the instructor's record (journal_faults.cpp)
  }
  pending_.flushed_t_s = session.time();
  pending_.checkpoint = last;
  Batch batch = std::move(pending_);
  if (worker_.TakeWritten(pending_)) {
    pending_.used = 0;
    pending_.commands_used = 0;
    pending_.checkpoint = false;
  } else {
    pending_ = Batch{};
  }
  worker_.Submit(std::move(batch));
}

void Journal::BindRow(const Row& row, sqlite3_stmt* stmt) {
  for (size_t k = 0; k < static_cast<size_t>(row.count); ++k) {
    const Value& v = row.values[k];
    const int i = static_cast<int>(k + 1);
    switch (v.kind) {
      case Value::Kind::kNull: sqlite3_bind_null(stmt, i); break;
      case Value::Kind::kInt: sqlite3_bind_int64(stmt, i, v.i); break;
      case Value::Kind::kReal: sqlite3_bind_double(stmt, i, v.d); break;
      case Value::Kind::kText: BindText(stmt, i, v.text); break;
    }
  }
}

void Journal::Execute(Batch& batch) {
  auto step = [this](sqlite3_stmt* s) {
    if (sqlite3_step(s) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db_));
    sqlite3_reset(s);
  };
  try {
    Exec("BEGIN");
    for (size_t r = 0; r < batch.used; ++r) {
      const Row& row = batch.rows[r];
      BindRow(row, row.stmt);
      step(row.stmt);
    }
    for (size_t k = 0; k < batch.commands_used; ++k) {
      CommandRow(batch.commands[k], command_row_);
      BindRow(command_row_, upsert_command_);
      step(upsert_command_);
    }
    sqlite3_bind_double(update_flushed_, 1, batch.flushed_t_s);
    step(update_flushed_);
    Exec("COMMIT");
    if (batch.checkpoint) {
      // The database file whole, the log empty (best effort: a reader holding it open may
      // keep the checkpoint from finishing; closing finishes it then).
      sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
      batch.checkpoint = false;
    }
  } catch (const std::exception& e) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    std::lock_guard<std::mutex> lock(mu_);
    error_ = fmt::format("journal {}: {}", path_, e.what());
  }
}

std::string Journal::error() const {
  worker_.Wait();
  std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

Journal::Value& Journal::Row::At(int index) {
  if (values.size() < static_cast<size_t>(index)) values.resize(static_cast<size_t>(index));
  // Parameters skipped over are NULL (a reused row's buffers hold its last statement's).
  for (int k = count; k < index - 1; ++k) values[static_cast<size_t>(k)].kind = Value::Kind::kNull;
  count = std::max(count, index);
  return values[static_cast<size_t>(index - 1)];
}
void Journal::Row::Int(int index, std::int64_t v) {
  Value& x = At(index);
  x.kind = Value::Kind::kInt;
  x.i = v;
}
void Journal::Row::Double(int index, double v) {
  Value& x = At(index);
  x.kind = Value::Kind::kReal;
  x.d = v;
}
void Journal::Row::Real(int index, double v) {
  if (std::isfinite(v)) Double(index, v);
  else Null(index);
}
void Journal::Row::Text(int index, std::string v) {
  Value& x = At(index);
  x.kind = Value::Kind::kText;
  x.text = std::move(v);
}
void Journal::Row::Null(int index) { At(index).kind = Value::Kind::kNull; }

Journal::Row& Journal::Add(sqlite3_stmt* stmt) {
  if (pending_.used == pending_.rows.size()) pending_.rows.emplace_back();
  Row& row = pending_.rows[pending_.used++];
  row.stmt = stmt;
  row.count = 0;
  return row;
}


namespace {

// The text of the file at `path` as read, empty when it cannot be read (the journal then
// records the hash of nothing, which no file matches).
std::string FileText(const std::string& path) {
  try {
    // issue 26: never a FIFO's wait; as large as the largest input a run reads
    return util::ReadInputFile(path, "run input", util::input::kOperatorFile.max_bytes, false);
  } catch (const std::invalid_argument&) {
    return {};
  }
}

}  // namespace

std::unique_ptr<Journal> MakeRunJournal(const Session& session, const std::string& dir,
                                        const std::string& mode, const std::string& procedure,
                                        const std::string& parent_dir, double branch_t_s,
                                        const RunInputs& inputs) {
  JournalRunInfo info;
  const sim::Scenario& sc = session.scenario();
  info.scenario_name = sc.name;
  info.scenario_path = sc.source_path;
  info.scenario_text = FileText(sc.source_path);
  info.seed = sc.seed;
  info.procedure = procedure;
  info.mode = mode;
  info.parent_dir = parent_dir;
  info.branch_t_s = branch_t_s;
  info.inputs = inputs;
  if (!inputs.opm_path.empty()) info.opm_text = FileText(inputs.opm_path);
  return std::make_unique<Journal>((std::filesystem::path(dir) / "session.db").string(), info);
}

}  // namespace tiltops::persistence
