// `tiltops serve` and `tiltops attach` (issue 29): their command lines. argv[1] is the
// command's name; each returns the process's exit code and throws std::invalid_argument for
// a bad command line.
#pragma once

namespace tiltops::station {

int RunServeCommand(int argc, char** argv);
int RunAttachCommand(int argc, char** argv);

}  // namespace tiltops::station
