// `--from DIR --at T` on the command line (issue 11): `tiltops --from DIR --at 12:00:00`
// (the console) and `tiltops run --from DIR --at 12:00:00 [--operator new.txt]` (headless)
// branch a run at a time or at a mark. The branch takes the parent's scenario, seed and
// procedure (giving them again is refused: the replay would not be the parent's), goes into a
// new folder (DIR-b1, DIR-b2, ... unless --out says), and records its parent and branch time
// in the journal and summary.json.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "console/console_app.hpp"
#include "scripting/headless_run.hpp"

namespace tiltops::cli {

// `tiltops run`: fills `o` from the plan. Throws std::invalid_argument "run: ..." (--at
// without --from, a bad --at, a parent that cannot be replayed, options that conflict).
void ApplyBranchOptions(const CLI::App& app, const std::string& from, const std::string& at,
                        scripting::RunOptions& o);

// The console: the same for ConsoleOptions (`o.branch` set).
void ApplyConsoleBranchOptions(const CLI::App& app, const std::string& from, const std::string& at,
                               console::ConsoleOptions& o);

}  // namespace tiltops::cli
