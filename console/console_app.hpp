// The operator console: `tiltops` with no subcommand.
#pragma once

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
};

// Runs until the operator quits; the run folder is always written. Returns the exit code.
int RunConsole(const ConsoleOptions& options);

}  // namespace tiltops::console
