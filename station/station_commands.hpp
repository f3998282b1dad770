// `tiltops serve` and `tiltops attach` (issue 29): their command lines. argv[1] is the
// command's name; each returns the process's exit code and throws std::invalid_argument for
// a bad command line.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "station/access.hpp"

namespace tiltops::station {

// --instructors, --operators, --observers (user or group names, comma-separated): who a host
// lets in (`tiltops serve`, `tiltops console --instructor --stations`).
struct AccessOptionValues {
  std::string instructors, operators, observers;
  bool any() const { return !instructors.empty() || !operators.empty() || !observers.empty(); }
};
void AddAccessOptions(CLI::App& app, AccessOptionValues& values);
// The host's policy: its own user an instructor, and the lists. Throws std::invalid_argument
// for a name that is neither a user nor a group.
AccessPolicy MakeAccessPolicy(const AccessOptionValues& values);

int RunServeCommand(int argc, char** argv);
int RunAttachCommand(int argc, char** argv);

}  // namespace tiltops::station
