// What a debrief reads of a run (issue 29): the rows of its session journal, session.db,
// opened read-only through persistence::JournalReader (the folder is hostile input: a symbolic
// link, a FIFO, a file that is not SQLite, a database without the journal's tables or with
// values of the wrong type are refused or read as what they are, never crash). Nothing else
// of the run folder is read.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace tiltops::debrief {

struct FaultRecord {
  int id = 0;
  std::string kind;    // sim::FaultKinds() name, e.g. "pivot_stuck"
  std::string text;    // "earth_sensor_bias roll +0.100 deg"
  std::string origin;  // "scenario", "instructor"
  double start_s = NAN, end_s = NAN;  // end: NaN while open-ended (until cleared or the run's end)
  bool cleared = false;
};

struct FaultEventRecord {
  double t_s = 0.0;
  int fault_id = 0;
  std::string text;  // "fault #1 pivot_stuck scheduled by instructor: ...", "... begins", ...
};

struct TimedLine {
  double t_s = 0.0;
  std::string source;  // events: who logged it (a procedure's name, "session", ...)
  std::string text;
};

struct CheckRecord {
  double t_s = 0.0;
  std::string procedure, text;
  bool passed = false, fatal = false;
};

struct CommandRecord {
  int id = 0;
  std::string kind, source, origin, state;
  double t_created = NAN, t_executed = NAN;
};

// One minute row of the journal's telemetry (deg; the estimate's view: est − ref).
struct TelemetryRecord {
  double t_s = 0.0;
  double roll_err = NAN, pitch_err = NAN, yaw_err = NAN;
  double eirp_loss_dB = NAN;  // schema 4: the estimate's EIRP loss at the target
  double stations_down = NAN; // schema 4: stations without link
};

struct SessionRecord {
  std::string dir, db_path;
  int schema_version = 0;
  bool has_service = false;  // the telemetry rows carry EIRP loss and stations (schema 4)
  std::map<std::string, std::string> run;  // the run table (scenario, seed, procedure, mode, flushed_t_s, ...)
  double end_s = 0.0;                      // run.flushed_t_s: the simulated time the journal reaches
  std::vector<FaultRecord> faults;
  std::vector<FaultEventRecord> fault_events;
  std::vector<TimedLine> instructor_inputs;  // the instructor's lines as typed
  std::vector<TimedLine> operator_inputs;    // the journal's inputs (source "operator")
  std::vector<TimedLine> alarms;             // every alarm event, as raised (events kind 'alarm')
  std::vector<TimedLine> procedure_events;   // events kind 'procedure'
  std::vector<CheckRecord> checks;
  std::vector<CommandRecord> commands;
  std::vector<TelemetryRecord> telemetry;
};

// Reads RUN_DIR/session.db. Throws std::invalid_argument "debrief RUN_DIR: ..." for a missing
// folder, one without session.db, a session.db that is not a readable tiltops journal (not
// SQLite, truncated, another schema, a table missing, more rows than kMaxRows or faults than
// kMaxFaults).
SessionRecord ReadSessionRecord(const std::string& run_dir);

inline constexpr long kMaxRows = 5000000;  // a table's rows at most (ten years of minute telemetry)
inline constexpr long kMaxFaults = 1000;   // faults at most (each is looked up in every list)

}  // namespace tiltops::debrief
