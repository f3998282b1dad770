// `tiltops serve` (issue 29): a session hosted for stations, without a terminal of its own
// (station/serve.hpp), and the options every host shares: who it lets in.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "station/access.hpp"

namespace tiltops::cli {

// --instructors, --operators, --observers (user or group names, comma-separated): who a host
// lets in (`tiltops serve`, `tiltops console --instructor --stations`).
struct AccessOptionValues {
  std::string instructors, operators, observers;
  bool any() const { return !instructors.empty() || !operators.empty() || !observers.empty(); }
};
void AddAccessOptions(CLI::App& app, AccessOptionValues& values);
// The host's policy: its own user an instructor, and the lists. Throws std::invalid_argument
// for a name that is neither a user nor a group.
station::AccessPolicy MakeAccessPolicy(const AccessOptionValues& values);

// argv[1] is "serve". Returns the exit code; throws std::invalid_argument on bad input.
int RunServeCommand(int argc, char** argv);

}  // namespace tiltops::cli
