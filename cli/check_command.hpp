// `tiltops check PROC.lua...`: syntax, command names and arguments, without running.
#pragma once

namespace tiltops::cli {

// argv[1] is "check". Returns the process exit code; throws std::invalid_argument on bad input.
int RunCheckCommand(int argc, char** argv);

}  // namespace tiltops::cli
