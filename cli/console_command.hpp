// `tiltops console` (also `tiltops` with options only): the ncurses operator console.
#pragma once

namespace tiltops::cli {

// argv[1] is "console". Returns the process exit code; throws std::invalid_argument on bad input.
int RunConsoleCommand(int argc, char** argv);

}  // namespace tiltops::cli
