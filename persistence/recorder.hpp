// The run folder: everything a session did, as files a user can read, plot and replay.
//   telemetry.csv  one row per telemetry frame (streamed in 1 MiB of whole rows, formatted
//                  beside the session: persistence/telemetry_writer.hpp)
//   events.csv     every command transition, operator action, procedure event (streamed;
//                  written through at every event that is not a routine command transition)
//   operator.txt   every operator input with its simulated time tag: an --operator file
//                  (written through at every line)
//   commands.csv   every command with its times, source, state and arguments, in id order
//                  (the header from the start; a command's row when it leaves memory, two
//                  days after it closed; the rest at every Finish)
//   summary.json   tracking, estimation, actuator use, checks, performance (at finish)
// Files hold whole rows only, whenever they are read (persistence/row_file.hpp). Every write
// is checked: the first failure is kept in error() ("cannot write DIR/telemetry.csv: No
// space left on device"), Session::AdvanceTo stops the run on it and Finish throws it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/command.hpp"
#include "control/event_log.hpp"
#include "control/session_record.hpp"
#include "persistence/row_file.hpp"
#include "control/telemetry_history.hpp"
#include "persistence/telemetry_writer.hpp"

namespace tiltops::persistence {

using control::Command;
using control::Event;
using control::FrameRecord;
using control::Session;

// The run folder's frame-rate files: the session's SessionRecorder (control/session_record.hpp).
class Recorder final : public control::SessionRecorder {
 public:
  // Creates `dir` (and parents). Throws std::invalid_argument naming the folder.
  explicit Recorder(const std::string& dir);
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Columns after the channels (issue 14: per-station service values); before the first frame.
  void SetExtraColumns(std::vector<std::string> names) override;
  // telemetry.csv keeps the first frame at or after each multiple of `every_s` (0: every
  // frame). WantsFrame(t) says whether the frame at t is one (and moves on when it is).
  void SetTelemetryEvery(double every_s) { telemetry_every_s_ = every_s; }
  // telemetry.csv formatted on a thread of its own (persistence/telemetry_writer.hpp); by
  // default where there is a second core. Before the first frame.
  void SetThreadedWriter(bool threaded) { threaded_writer_ = threaded; }
  bool WantsFrame(double t) override;
  void WriteFrame(const FrameRecord& r, const std::vector<double>& extra) override;
  void WriteFrame(const FrameRecord& r) { WriteFrame(r, {}); }
  void WriteEvent(const Event& e) override;
  void WriteOperatorInput(double t, const std::string& line) override;
  // A command leaving the session's memory (CommandQueue::Retire), in id order.
  void WriteCommand(const Command& c) override;
  // Writes the commands still in memory after the retired ones in commands.csv, replaces
  // summary.json whole, and flushes everything (callable repeatedly). Throws
  // std::runtime_error(error()) when any write failed.
  void Finish(const Session& session, const std::string& summary_json) override;
  void Flush();
  const std::string& dir() const { return dir_; }
  // A write to the run folder failed: what and where ("cannot write PATH: REASON").
  bool failed() const override { return !error_.empty(); }
  const std::string& error() const override { return error_; }

 private:
  void CheckFiles();

  std::string dir_;
  RowFile telemetry_file_;  // until the header: then the writer's
  std::unique_ptr<TelemetryWriter> telemetry_;
  std::vector<double> row_;
  bool threaded_writer_ = TelemetryWriter::SecondCoreFree();
  RowFile events_, operator_, commands_;
  std::string error_;
  void WriteHeaderOnce();
  std::vector<std::string> extra_columns_;
  bool header_written_ = false;
  double telemetry_every_s_ = 0.0, next_frame_t_ = -1e300;
};

// Fixed-point text of v with `decimals` (0–9) digits, rounded half away from zero; general
// format beyond 9e15 / 10^decimals. WriteFixed writes at most 48 characters at `out` and
// returns the end.
char* WriteFixed(char* out, double v, int decimals);
void AppendFixed(std::string& out, double v, int decimals);
std::string CsvQuote(const std::string& s);
std::string JsonQuote(const std::string& s);

}  // namespace tiltops::persistence
