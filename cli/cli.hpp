// The command-line front end: a thin dispatcher over the sub-commands (console, run,
// reference, plot, check, test), each in its own console/<name>_command.cpp with a
// generated --help. Exit codes: 0 ok, 1 a check failed, 2 bad input or error.
#pragma once

#include <span>

namespace tiltops::cli {

int RunCli(int argc, char** argv);

// One row a sub-command: the dispatch, `tiltops --help` and `tiltops help` are made from it.
struct Subcommand {
  const char* name;
  int (*run)(int argc, char** argv);  // argv[1] is `name`
  const char* summary;                // one line for `tiltops --help` and `tiltops help`
};
std::span<const Subcommand> Subcommands();

}  // namespace tiltops::cli
