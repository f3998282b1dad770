// `tiltops run`: a headless run of the ground loop (and a procedure) into a run folder.
#pragma once

namespace tiltops::cli {

// argv[1] is "run". Returns the process exit code; throws std::invalid_argument on bad input.
int RunRunCommand(int argc, char** argv);

}  // namespace tiltops::cli
