// Rewind and branch (issue 11): the point where a new run leaves its parent.
//
// A run is deterministic in (scenario, seed, procedure, time-tagged inputs), so the state of
// a session at time T is restored by replaying the parent journal's inputs before T on a
// fresh session of the same scenario (docs/design.md, "One clock, one thread,
// deterministic"). This file reads what a replay needs from the parent's session.db (the run
// keys and the `inputs` table), resolves `--at` (a time in the one time grammar, or the name
// of an instructor's `mark`), and refuses what cannot be replayed faithfully: a folder without
// a journal, a time beyond what the parent flushed, a scenario file whose text no longer hashes
// to the journal's scenario_hash. The replay itself is the caller's (the console's frame-free
// loop, or the headless run's operator lines): both execute the same lines at the same times.
//
// A time T replays the inputs strictly before T (inputs typed at T itself are the branch's to
// make again or not); a mark replays every input up to and including the mark line, at the
// mark's time, so what was typed at that instant before the mark is kept.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/operator_language.hpp"

namespace tiltops::scripting {

struct JournalInput {
  long seq = 0;
  double t_s = 0.0;
  std::string line;
};

// What a parent run's journal says about it.
struct ParentRun {
  std::string dir;              // the run folder as given
  std::string db_path;          // DIR/session.db
  std::string scenario_name;
  std::string scenario_path;    // as recorded
  std::string scenario_hash;    // FNV-1a 64 of the scenario file (persistence::HashText)
  std::uint64_t seed = 0;
  std::string procedure;        // empty: the ground loop alone
  std::string mode;             // "console", "headless"
  double end_t_s = 0.0;         // the simulated time of its journal's last flush
  // Its --answer KEY=VALUE (in the order given), --opm FILE (with the hash of the text it
  // ran) and --instructor: a branch runs with them again.
  std::vector<std::pair<std::string, std::string>> answers;
  std::string opm_path, opm_hash;
  bool instructor = false;
  std::vector<JournalInput> inputs;
  // The instructor's lines (live faults and their clearing); `seq` here is the number of
  // operator inputs entered before the line (journal instructor_inputs.after_input).
  std::vector<JournalInput> instructor_inputs;
};

// A mark: an instructor's named point (`mark NAME`, an operator-language line).
struct JournalMark {
  std::string name;
  double t_s = 0.0;
  long seq = 0;
};

struct BranchPoint {
  ParentRun parent;
  double t_s = 0.0;             // where the branch leaves the parent
  std::string label;            // "12:00:00" or "mark before-node", for messages
  std::string scenario_file;    // the scenario file to load (its hash checked)
  std::vector<control::TimedOperatorLine> replay;  // the parent's inputs before the branch
  // Every `answer` line of the parent, (time, KEY): a headless parent's prompt waited for
  // them (scripting::EngineOptions::scheduled_answers), so the replay's prompts must too.
  std::vector<std::pair<double, std::string>> parent_answers;
};

// Reads DIR/session.db. Throws std::invalid_argument "WHAT DIR: ..." (no such folder, no
// journal, not an SQLite database, another schema version, a run without a scenario file).
// `what` names the option in messages ("--from", "rewind").
ParentRun ReadParentRun(const std::string& dir, const std::string& what = "--from");

// The marks in a parent's inputs, oldest first.
std::vector<JournalMark> MarksOf(const ParentRun& parent);

// Resolves `at` against the parent (a time tag, or a mark name: the latest mark of that name)
// and checks the scenario file and the parent's --opm file. Throws std::invalid_argument
// naming the option, the text and what was expected: a malformed time, a time beyond the
// parent's end, an unknown mark, a scenario or OPM file that is gone or whose hash differs
// from the journal's (both hashes named).
BranchPoint PlanBranch(const ParentRun& parent, const std::string& at, const std::string& what = "--from");
BranchPoint PlanBranch(const std::string& dir, const std::string& at, const std::string& what = "--from");

// A headless branch's operator lines: the parent's replayed inputs, then `own` (the lines of
// the --operator `file`), which must all be at the branch time or later. Throws
// std::invalid_argument "operator FILE:LINE: ..." for one before it.
std::vector<control::TimedOperatorLine> BranchOperatorLines(const BranchPoint& branch, const std::string& file,
                                                            std::vector<control::TimedOperatorLine> own);

// The first free folder DIR-b1, DIR-b2, ... beside DIR.
// Issue 29: the operator line that starts `path` at a branch point (`proc run PATH`).
// Throws std::invalid_argument for a path the operator language cannot carry (blank in it).
std::string BranchProcedureLine(const std::string& path);

std::string NextBranchDir(const std::string& dir);

// summary.json's "branch" member: {"parent": DIR, "parent_scenario_hash": H, "t_s": T,
// "at": LABEL, "inputs_replayed": N}.
nlohmann::ordered_json BranchSummary(const BranchPoint& branch);

// After the replay: the branch's journal (`branch_db`, flushed up to the branch point) against
// the parent's, row by row over the minute telemetry before the branch time. Empty when they
// agree exactly; else what diverged and where (a parent whose journal does not hold all its
// inputs: one journaled before --answer, --opm and --instructor were, or another tiltops).
// Never throws for a journal it cannot read: that is said in the text.
std::string CheckReplay(const BranchPoint& branch, const std::string& branch_db);

// The event a branch logs where it leaves its parent: "branch of DIR at T (LABEL): N parent
// input(s) replayed; from here on this run's own".
std::string BranchEventText(const BranchPoint& branch);

// `mark NAME`'s NAME when `line` is a mark line, else empty.
std::string MarkName(const std::string& line);

}  // namespace tiltops::scripting
