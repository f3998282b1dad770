// The replay of a console session (issue 29): the `tiltops run` command line, printed when
// the console ends, that gives the same session headless. A session is decided by its
// scenario, seed, procedure, --instructor (a procedure may read the truth), a headless
// parent's --opm and --answer values (a branch runs with them), and the time-tagged lines
// every station entered: the run folder's inputs.txt holds the operator's and the
// instructor's in the order entered (control/operator_language.hpp, LoadInputsFile), so
// `--inputs DIR/inputs.txt` replays the instructor's faults in their place among the
// operator's inputs.
#pragma once

#include <string>
#include <vector>

#include "console/console_app.hpp"

namespace tiltops::control {
class Session;
}

namespace tiltops::console {

// argv of the replay ("tiltops", "run", ...) of the session `s` run with `options` (the
// console's options now: after a rewind, the branch's folder and parent).
std::vector<std::string> ReplayArguments(const ConsoleOptions& options, const control::Session& s);
// The replay's duration: the session's time rounded up to the millisecond printed, so that
// an input typed at the very instant of quitting is inside the replay too.
double ReplayDuration(double t_s);
// `args` as one line a POSIX shell reads back into the same words (single quotes where needed).
std::string ShellLine(const std::vector<std::string>& args);

}  // namespace tiltops::console
