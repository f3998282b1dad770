// The session journal: session.db, an SQLite database in WAL mode beside the run folder's
// files. It holds what an operator's log needs and what survives a crash: the run (its
// scenario, the scenario's hash, seed, parent run and branch time), every operator input,
// every event (command transitions, operator actions, procedure events, checks, alarms),
// every command with its final life cycle, alarms and acknowledgements, checks, and the
// telemetry decimated to one row a simulated minute (the full rate stays in telemetry.csv).
//
// Writes are grouped into one transaction per flush, and the session flushes every
// kFlushWall_s of wall time or kFlushFrames frames (checked at frame boundaries), at the
// end, and when asked. The
// rows of a flush are collected on the session's thread (copies: the session goes on; the
// commands as copies of themselves, made into rows on the journal's thread) and
// executed on the journal's own thread where there is a second core, inline otherwise;
// Flush() returns when they are committed, the periodic flush of OnFrame does not wait. In
// WAL mode a committed transaction is in the -wal file once write() returns, so a kill -9
// of the process at any moment loses at most the work since the last committed flush and
// never leaves the database unreadable (SQLite's atomic commit). A power cut may lose more
// (synchronous = NORMAL): this journal protects against crashes, not against the disk.
//
// The schema is stable and versioned (PRAGMA user_version = kSchemaVersion); the tables
// are in docs/operators.md, "The session journal".
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "persistence/batch_worker.hpp"
#include "control/command.hpp"
#include "control/alarms.hpp"
#include "control/event_log.hpp"
#include "control/session_record.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace tiltops::persistence {

using control::Command;
using control::Event;
using control::Session;
using control::Alarm;

// 2: commands.verification, t_verified, verification_reason (issue 11).
// 3: instructor_inputs, the instructor's lines, so that a rewind replays live faults.
inline constexpr int kJournalSchemaVersion = 3;

struct RunInputs {
  std::vector<std::pair<std::string, std::string>> answers;
  std::string opm_path;
  bool instructor = false;
};

struct JournalRunInfo {
  std::string scenario_name;
  std::string scenario_path;
  std::string scenario_text;   // the scenario file as read (may be empty)
  std::uint64_t seed = 0;
  std::string procedure;       // procedure path, empty for the ground loop alone
  std::string mode;            // "headless", "console", "test"
  std::string parent_dir;      // a branch: the run it was rewound from
  double branch_t_s = -1.0;    // a branch: the simulated time it branched at
  std::string version;
  // The rest of what decides the run, so that a branch replays it (issue 11): --answer
  // KEY=VALUE in the order given, --opm FILE with its text, --instructor.
  RunInputs inputs;
  std::string opm_text;        // the --opm file as read (its hash is what a branch checks)
};

// FNV-1a 64-bit of a text, as 16 hex digits (the scenario's identity in the journal).
std::string HashText(const std::string& text);

// SQLite without its memory statistics (nothing here reads them), which otherwise take a
// process-wide mutex at every allocation SQLite makes. Only before SQLite's first use (a
// later call does nothing): main() calls it first, and so does every Journal.
void ConfigureSqlite();

class Journal final : public control::SessionJournal {
 public:
  static constexpr double kFlushWall_s = 0.25;
  // And at least every this many frames (an hour of 2-s frames): a fast headless run's
  // flushes stay small (their rows are copies in memory until committed).
  static constexpr long kFlushFrames = 1800;
  static constexpr double kTelemetryEvery_s = 60.0;

  // Creates (or replaces) `path`. Throws std::runtime_error naming the file on failure.
  // `threaded`: commit on a thread of its own (by default where SecondCoreFree()).
  Journal(const std::string& path, const JournalRunInfo& info, bool threaded = SecondCoreFree());
  // A second core, and SQLite in serialized mode (the session's thread prepares and reads
  // on the connection the journal's thread writes with).
  static bool SecondCoreFree();
  ~Journal() override;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // At every frame: buffers the minute telemetry and flushes, without waiting, when
  // kFlushWall_s of wall time or kFlushFrames frames have passed since the last flush.
  void OnFrame(const Session& session) override;
  // A command leaving the session's memory (CommandQueue::Retire): kept until a flush writes
  // its final row (kRetiringPerBatch of them a flush).
  void OnRetire(const Command& c) override { retiring_.push_back(c); }
  // Writes everything new in the session (one transaction, more when a burst of retired
  // commands needs several batches); returns once it is committed.
  void Flush(const Session& session) override;
  // The session's end: hands over everything new, the last batch followed by a checkpoint
  // that empties the write-ahead log (which closing the database would otherwise do on the
  // session's thread: two fsyncs, 11 ms here), and returns at once; Wait() for it.
  void FinalFlush(const Session& session) override;
  void Wait() const override { worker_.Wait(); }
  // Commands that have left the session's memory (ids below `before_id`), newest first, at
  // most `limit`, leaving out the routine pitch updates that executed (what the console's
  // history pages back to; journal_read.cpp). Those retired since the last flush included.
  using RetiredCommand = control::RetiredCommand;
  std::vector<RetiredCommand> RetiredCommands(int before_id, size_t limit) const override;
  // The events before `before_seq`, oldest first, at most `limit` (the newest of them): what
  // the console's log pages back to past those memory keeps (journal_read.cpp).
  std::vector<Event> EventsBefore(long before_seq, size_t limit) const override;
  // The last event seq handed to the database (memory may drop the events up to it).
  long events_submitted() const override { return static_cast<long>(events_done_); }
  // The last flush that failed (empty when all went well); waits for the flushes under way.
  std::string error() const override;
  const std::string& path() const override { return path_; }

 private:
  // One statement execution, its parameters by index: collected on the session's thread
  // (a command's, on the journal's: Batch::commands).
  struct Value {
    enum class Kind : unsigned char { kNull, kInt, kReal, kText } kind = Kind::kNull;
    std::int64_t i = 0;
    double d = 0.0;
    std::string text;
  };
  struct Row {
    sqlite3_stmt* stmt = nullptr;
    std::vector<Value> values;  // values[k] binds parameter k + 1, for k < count
    int count = 0;              // (a reused row keeps its buffers beyond count)
    Value& At(int index);
    void Int(int index, std::int64_t v);
    void Double(int index, double v);  // as sqlite3_bind_double (NaN is stored as NULL)
    void Real(int index, double v);    // NULL unless finite
    void Text(int index, std::string v);
    void Null(int index);
  };
  // A flush's rows. A batch the journal's thread has committed comes back to be filled
  // again (BatchWorker::TakeWritten): its rows' buffers are reused, not allocated anew.
  // Commands go as copies and become rows on the journal's thread (their arguments' text
  // is formatted there): a day of 20-s pitch updates was most of a flush's work.
  struct Batch {
    std::vector<Row> rows;  // rows[0 .. used) are this flush's
    size_t used = 0;
    std::vector<Command> commands;  // commands[0 .. commands_used): upserted after the rows
    size_t commands_used = 0;
    double flushed_t_s = 0.0;
    bool checkpoint = false;  // after the commit: the session's last batch (FinalFlush)
  };
  Row& Add(sqlite3_stmt* stmt);
  void Submit(const Session& session, bool last = false);  // collects a flush and hands it over
  void Execute(Batch& batch);           // one transaction (the journal's thread, or inline)

  void Exec(const char* sql);
  sqlite3_stmt* Prepare(const char* sql);
  void WriteCommands(const Session& session);
  template <typename C>
  void AddCommand(C&& c);  // a Command, copied or moved into the batch being collected
  static void CommandRow(const Command& c, Row& row);  // the upsert's parameters
  static void BindRow(const Row& row, sqlite3_stmt* stmt);
  void WriteFaults(const Session& session);  // journal_faults.cpp (issue 11)

  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<sqlite3_stmt*> statements_;
  sqlite3_stmt* insert_event_ = nullptr;
  sqlite3_stmt* insert_input_ = nullptr;
  sqlite3_stmt* upsert_command_ = nullptr;
  sqlite3_stmt* upsert_alarm_ = nullptr;
  sqlite3_stmt* insert_check_ = nullptr;
  sqlite3_stmt* insert_tlm_ = nullptr;
  sqlite3_stmt* update_flushed_ = nullptr;  // run.flushed_t_s: the simulated time of the last flush
  Row command_row_;  // Execute's (the journal's thread, or inline)

  size_t events_done_ = 0, inputs_done_ = 0, checks_done_ = 0;
  size_t fault_events_done_ = 0;
  sqlite3_stmt* insert_fault_event_ = nullptr;  // prepared at the first fault
  sqlite3_stmt* upsert_fault_ = nullptr;
  size_t instructor_inputs_done_ = 0;
  sqlite3_stmt* insert_instructor_input_ = nullptr;  // prepared at the first instructor line
  std::vector<int> touched_commands_;  // ids named by events since the last flush
  std::vector<int> open_commands_;     // ids still open at the last flush
  int last_command_seen_ = 0;  // the newest command id written
  std::deque<Command> retiring_;  // retired, not yet in a batch (oldest first)
  static constexpr size_t kRetiringPerBatch = 512;
  // id → the alarm as last written: a row changes when the board's does, and an alarm the
  // board dropped (acknowledged and cleared) gets its last state written (issue 28).
  std::map<int, Alarm> alarm_state_;
  std::vector<std::vector<double>> tlm_pending_;
  double next_tlm_t_ = 0.0;
  std::chrono::steady_clock::time_point last_flush_;
  Batch pending_;  // the flush being collected
  long frames_since_flush_ = 0;

  mutable std::mutex mu_;  // error_
  std::string error_;
  // Last: its thread uses the rest. Bounded: a flush is a quarter second of the session's
  // work at most, its rows a tenth of that.
  BatchWorker<Batch> worker_;
};

// The journal of a run folder: DIR/session.db for `session`'s scenario (its file read back
// for the hash), in `mode` ("headless", "console"), running `procedure` (may be empty); a
// branch (issue 11) names its parent run folder and the simulated time it left it at.
// `inputs`: the run's --answer, --opm (its file read for the journal) and --instructor.
std::unique_ptr<Journal> MakeRunJournal(const Session& session, const std::string& dir,
                                        const std::string& mode, const std::string& procedure,
                                        const std::string& parent_dir = {}, double branch_t_s = -1.0,
                                        const RunInputs& inputs = {});

}  // namespace tiltops::persistence
