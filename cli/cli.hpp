// The command-line front end: a thin dispatcher over the sub-commands (console, run,
// reference, plot, check, test), each in its own console/<name>_command.cpp with a
// generated --help. Exit codes: 0 ok, 1 a check failed, 2 bad input or error.
#pragma once

namespace tiltops::cli {

int RunCli(int argc, char** argv);

}  // namespace tiltops::cli
