// A headless run: scenario + optional procedure + optional operator file → run folder.
// The same executor serves `tiltops run`, `tiltops test` and the replay of a console
// session. The exit code and summary.json's "result" come from one verdict
// (control/run_verdict.hpp): 0 pass; 1 a check failed, the procedure was aborted or an
// operator line was rejected; 2 bad input or an error (a procedure's Lua error, a failed
// write, a rejected operator line with strict_operator); 128 + N interrupted by signal N.
// Each rejected operator line is printed on `log` as "FILE:LINE: LINE: why".
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/run_verdict.hpp"
#include "scripting/branch_point.hpp"

namespace tiltops::control {
class Session;
}

namespace tiltops::scripting {

class ProcedureEngine;

struct RunOptions {
  std::string procedure_path;   // empty: the ground loop alone
  std::string scenario_path;    // empty: the default scenario
  double duration_s = NAN;      // NaN: the scenario's default duration
  std::optional<std::uint64_t> seed;
  std::string operator_path;    // time-tagged operator lines; a prompt that one of its
                                // `answer KEY` lines answers waits for it (console replay)
  // Issue 29: every station's time-tagged lines, role-tagged (a run folder's inputs.txt,
  // control::LoadInputsFile): operator and instructor lines replayed in the order entered.
  // One of operator_path and inputs_path at most.
  std::string inputs_path;
  std::string out_dir;          // empty: no files
  double telemetry_every_s = 0.0;  // telemetry.csv: one row per frame (0) or per this period
  bool journal = true;          // with out_dir: the session journal session.db (campaign runs go without)
  std::vector<std::pair<std::string, std::string>> answers;  // for ask/confirm prompts not answered by operator_path
  bool instructor = false;      // procedures may read truth
  bool progress = false;        // a progress line on stderr
  std::string opm_path;         // issue 13: the scenario's orbit (truth and knowledge) from an OPM
  // Added for `tiltops test`:
  std::string scenario_source;  // a scenario as Lua text (instead of scenario_path)
  std::string scenario_name;    // its name for messages and `extends` (default "inline")
  bool stop_when_done = false;  // end the run when the procedure ends
  bool strict_operator = false; // a rejected operator line ends the run: exit 2 (CI)
  std::optional<control::FailOn> fail_on;  // issue 28 --fail-on; unset: the scenario's fail_on
  int instruction_limit = 0;    // 0: the engine's default
  // Issue 11: a branch (`tiltops run --from DIR --at T`): the parent's inputs before T are
  // replayed first (operator_path's lines must be at T or later), prompts wait as the parent's
  // did up to T, and the journal and summary.json name the parent and the branch time.
  // scenario_path, seed and procedure_path must be the parent's (the caller sets them).
  std::optional<BranchPoint> branch;
  // Issue 29: with a branch, a procedure started at the branch point beside the parent's:
  // the operator line `proc run PATH` at the branch time (an input like any other: the
  // branch's inputs.txt replays it).
  std::string branch_procedure;
  // Called before the session is destroyed (tests inspect events, commands, checks).
  std::function<void(const control::Session&, const ProcedureEngine*)> inspect;
  // Sees every event of the run as it is logged (memory keeps only the newest: EventLog).
  std::function<void(const control::Event&)> on_event;
};

struct RunOutcome {
  int exit_code = 0;
  std::string message;          // one line for the user
  double wall_s = 0.0;
  double sim_s = 0.0;
  int checks_passed = 0, checks_failed = 0;
  // Added: how the procedure ended ("" without one).
  std::string procedure_state;  // "finished", "failed", "aborted", "waiting", ...
  std::string procedure_outcome;  // issue 29: the state, or "finished, N check(s) failed"
  std::string procedure_error;  // "file:line: message"
  std::string procedure_traceback;
  std::string result;           // summary.json's "result": pass, fail, aborted, interrupted, error
  int operator_rejected = 0;    // operator lines the session refused
  std::string verdict_line;     // "PASS with 2 red alarms, 4 commands failed verification"
};

// Never throws for bad input: reports it in the outcome (exit code 2) and on `log`.
RunOutcome RunHeadless(const RunOptions& options, std::ostream& log);

// The files a session writes into its run folder (the recorder's, the journal's).
const std::vector<std::string>& RunFolderFiles();
// issue 26: the run folder `out` of a run or console session is never one of its inputs,
// never holds one of them under a name it writes, and never is (or is inside) `parent_run`,
// the folder a branch replays (its journal would be rewritten). Throws std::invalid_argument.
void CheckRunFolder(const std::string& out, const std::string& scenario, const std::string& procedure,
                    const std::string& operator_file, const std::string& opm, const std::string& parent_run,
                    const std::string& inputs_file = {});

}  // namespace tiltops::scripting
