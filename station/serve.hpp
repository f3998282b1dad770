// `tiltops serve` (issue 29): the session hosted without a terminal of its own. Stations
// attach to RUN_DIR/station.sock (`tiltops attach RUN_DIR --role ...`); the clock starts
// paused and is the instructor's. It runs until SIGINT, SIGTERM or SIGHUP; then every
// station is told, and the run folder is written as a console session's.
#pragma once

#include <string>
#include <vector>

#include "console/console_app.hpp"

namespace tiltops::station {

struct ServeOptions {
  console::ConsoleOptions console;  // out_dir required: the socket lives there
  std::vector<std::string> instructors, operators, observers;  // user or group names
};

// Returns the verdict's exit code (as the console's).
int RunServe(const ServeOptions& options);

}  // namespace tiltops::station
