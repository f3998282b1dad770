// What the session writes down, as the two interfaces it owns (docs/design.md, "Floor plan"):
// the run folder's frame-rate files (telemetry.csv, events.csv, commands.csv, operator.txt,
// summary.json) and the session journal (session.db). persistence/recorder.hpp and
// persistence/journal.hpp implement them; the session calls only these, so control/ never
// includes the room above it. Whoever builds a session (a headless run, the console, a test)
// makes the persistence objects and attaches them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "control/command.hpp"
#include "control/event_log.hpp"
#include "control/telemetry_history.hpp"

namespace tiltops::control {

class Session;

// The frame-rate record of a run folder.
class SessionRecorder {
 public:
  virtual ~SessionRecorder() = default;
  // The service columns after the frame's own (their names, once, before the first frame).
  virtual void SetExtraColumns(std::vector<std::string> names) = 0;
  // Whether the frame at t is one telemetry.csv keeps (--telemetry-every).
  virtual bool WantsFrame(double t) = 0;
  virtual void WriteFrame(const FrameRecord& r, const std::vector<double>& extra) = 0;
  virtual void WriteEvent(const Event& e) = 0;
  virtual void WriteOperatorInput(double t, const std::string& line) = 0;
  virtual void WriteCommand(const Command& c) = 0;
  // The rest of the folder (commands still in memory, summary.json) at the session's end.
  virtual void Finish(const Session& session, const std::string& summary_json) = 0;
  // A write that failed (disk full, folder gone): the session ends the run with it.
  virtual bool failed() const = 0;
  virtual const std::string& error() const = 0;
};

// A command that has left the session's memory, as the journal kept it.
struct RetiredCommand {
  Command command;   // its arguments (value, rate, tau, ...) are in `args` only
  std::string args;  // DescribeArgs as written
};

// The session journal: fed at every frame, flushed at marks, faults and the end; it also
// pages back what memory no longer keeps (the console's log and history).
class SessionJournal {
 public:
  virtual ~SessionJournal() = default;
  virtual void OnFrame(const Session& session) = 0;
  virtual void OnRetire(const Command& c) = 0;
  // Hands everything since the last flush to the database (a mark, a fault, a rewind).
  virtual void Flush(const Session& session) = 0;
  // The last flush, with the checkpoint; Wait() for it to be written.
  virtual void FinalFlush(const Session& session) = 0;
  virtual void Wait() const = 0;
  // The last event seq handed to the database (memory may drop the events up to it).
  virtual long events_submitted() const = 0;
  // Commands that have left memory (ids below `before_id`), newest first, at most `limit`,
  // leaving out the routine pitch updates that executed.
  virtual std::vector<RetiredCommand> RetiredCommands(int before_id, std::size_t limit) const = 0;
  // The events before `before_seq`, oldest first, at most `limit` (the newest of them).
  virtual std::vector<Event> EventsBefore(long before_seq, std::size_t limit) const = 0;
  // The last flush that failed (empty when all went well); waits for the flushes under way.
  virtual std::string error() const = 0;
  virtual const std::string& path() const = 0;
};

}  // namespace tiltops::control
