// The operator console: `tiltops` with no subcommand.
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace tiltops::scripting {
struct BranchPoint;
}

namespace tiltops::console {

struct ConsoleOptions {
  std::string scenario_path;    // resolved path
  std::string procedure_path;   // empty with no_procedure
  bool no_procedure = false;
  double warp = 60.0;           // simulated seconds per wall second
  std::string out_dir;          // the session's run folder
  bool instructor = false;      // the truth column may be toggled on
  // Issue 11: a branch (--from DIR --at T): the parent's inputs are replayed up to T, then
  // the operator has the session (console/console_rewind.cpp).
  std::shared_ptr<const scripting::BranchPoint> branch;
  // Issue 29: with a branch, a procedure started at the branch point beside the parent's
  // (`proc run PATH`, an operator input: the branch's own replay starts it again).
  std::string branch_procedure;
};

class ConsoleSession;

// Issue 29: what else a console's frame loop serves while it waits for a key (the instructor's
// console hosting stations: station/). Wait returns when terminal_fd has input or timeout_ms
// has passed, having served its own sockets meanwhile.
class LoopCompanion {
 public:
  virtual ~LoopCompanion() = default;
  virtual void Wait(int terminal_fd, int timeout_ms) = 0;
  // Who sits at the host's terminal (its Unix user): named in the journal and the header.
  virtual std::string host_user() const = 0;
};
using CompanionFactory = std::function<std::unique_ptr<LoopCompanion>(ConsoleSession& session)>;

// Runs until the operator quits; the run folder is always written. Returns the exit code.
// `companion` (optional) is made for the console's session before the terminal starts.
int RunConsole(const ConsoleOptions& options, const CompanionFactory& companion = {});

}  // namespace tiltops::console
