// `tiltops console` (also `tiltops` with options only): the ncurses operator console.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "console/console_app.hpp"

namespace tiltops::cli {

// The options that start a console session (--scenario, --procedure, --no-procedure, --warp,
// --out), shared by `tiltops console` and `tiltops serve` (issue 29).
struct SessionOptionValues {
  std::string scenario, procedure, warp, out;
  bool no_procedure = false;
};
void AddSessionOptions(CLI::App& app, SessionOptionValues& values);
// After parsing: the session's options, checked (std::invalid_argument naming the option).
console::ConsoleOptions MakeSessionOptions(const CLI::App& app, const SessionOptionValues& values);

// argv[1] is "console". Returns the process exit code; throws std::invalid_argument on bad input.
int RunConsoleCommand(int argc, char** argv);

}  // namespace tiltops::cli
