// The operator console: `tiltops` with no subcommand.
#pragma once

#include <string>

namespace tiltops::console {

struct ConsoleOptions {
  std::string scenario_path;    // resolved path
  std::string procedure_path;   // empty with no_procedure
  bool no_procedure = false;
  double warp = 60.0;           // simulated seconds per wall second
  std::string out_dir;          // the session's run folder
  bool instructor = false;      // the truth column may be toggled on
};

// Runs until the operator quits; the run folder is always written. Returns the exit code.
int RunConsole(const ConsoleOptions& options);

}  // namespace tiltops::console
