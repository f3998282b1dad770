// What every sub-command of `tiltops` shares: its CLI11 parser, the generated --help, and
// one way to report bad command lines (exit 2, the option named: "tiltops run: unknown
// option --durashun (see tiltops run --help)"). A sub-command file builds its CLI::App,
// then calls ParseSubcommand; the dispatcher (cli/cli.cpp) catches what it throws.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace tiltops::cli {

// Parses argv[2..] with `app`, a CLI::App named "tiltops NAME" (argv[1] is NAME). Unknown
// arguments are collected rather than left to CLI11's error, so that the first unknown
// option is named. Returns the positional arguments left over after the app's own
// positionals, or throws std::invalid_argument
// "NAME: unknown option --x (see tiltops NAME --help)" / "NAME: <CLI11's reason>".
// When --help was asked, prints the generated help and sets `help_shown`.
std::vector<std::string> ParseSubcommand(CLI::App& app, int argc, char** argv, bool& help_shown);

// Numbers of options: util::ParseNumber / util::ParseDuration with the option's Field
// (util/number.hpp), the one parse-and-bound path.

}  // namespace tiltops::cli
