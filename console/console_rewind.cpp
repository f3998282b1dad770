// Rewind and branch in the console (issue 11): `tiltops --from DIR --at T` and the console
// word `rewind TIME|MARK`. The parent's inputs before the branch point are replayed on a fresh
// session exactly as the console ran them (advance to the input's time, then execute the line:
// the order of work of console_controller.cpp's frames and of a headless --operator replay),
// without frames, pacing or drawing, so a day of history takes a fraction of a second and the
// branch's telemetry up to the branch point is the parent's, byte for byte. Then the console
// is the operator's again, paused at the branch point, in a new run folder.
#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "console/console_controller.hpp"
#include "console/console_session.hpp"
#include "control/instructor_language.hpp"
#include "persistence/journal.hpp"
#include "control/operator_language.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::console {

void ConsoleSession::ReplayEngineOptions(const scripting::BranchPoint& branch, scripting::EngineOptions& eo) {
  // A console parent's prompts waited for the operator; a headless parent's took their answer
  // from its operator file's `answer` lines (waiting for them) or the default at once.
  eo.interactive = branch.parent.mode == "console";
  if (!eo.interactive) {
    for (const auto& a : branch.parent_answers) eo.scheduled_answers.push_back(a);
  }
}

void ConsoleSession::AdvanceSessionTo(double t) {
  // A halt (a procedure's request) pauses a console frame; the replay goes on as the
  // operator's Space did. A failed integration ends the replay: the branch cannot be made.
  while (session_->time() < t) {
    const control::AdvanceResult r = session_->AdvanceTo(t);
    if (r.status == control::AdvanceResult::Status::kFailed) {
      throw std::runtime_error(fmt::format("rewind: the replay failed at {}: {}", util::FormatClock(session_->time()),
                                           r.message));
    }
  }
}

void ConsoleSession::ReplayBranch(const scripting::BranchPoint& branch) {
  const Clock::time_point wall0 = Clock::now();
  int rejected = 0, instructor_lines = 0;
  for (const control::TimedOperatorLine& l : branch.replay) {
    AdvanceSessionTo(l.t_s);
    if (l.instructor) {  // a live fault or its clearing: the instructor's record only
      if (control::ExecuteInstructorLine(*session_, l.line).ok) ++instructor_lines;
      continue;
    }
    const control::OperatorResult r = control::ExecuteOperatorLine(*session_, l.line, engine_->ControlFor(l.line));
    if (!r.ok) {
      // As RunOperatorLine and a headless run record it: events.csv tells the same story.
      session_->Log(control::EventKind::kError, "operator", l.line + ": " + r.message);
      ++rejected;
    }
    replayed_lines_.push_back(l.line);  // the : line's history (Up, Ctrl-R) at every terminal
  }
  AdvanceSessionTo(branch.t_s);
  if (engine_ != nullptr) engine_->set_interactive(true);
  if (!options_.branch_procedure.empty()) {  // issue 29: --procedure with --from, beside the parent's
    const std::string line = scripting::BranchProcedureLine(options_.branch_procedure);
    const control::OperatorResult r = control::ExecuteOperatorLine(*session_, line, engine_->ControlFor(line));
    session_->Log(r.ok ? control::EventKind::kInfo : control::EventKind::kError, "operator", line + ": " + r.message);
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  session_->Log(control::EventKind::kInfo, "console", scripting::BranchEventText(branch));
  std::string diverged;
  if (control::SessionJournal* j = session_->journal()) {
    j->Flush(*session_);
    diverged = scripting::CheckReplay(branch, j->path());
    if (!diverged.empty()) session_->Log(control::EventKind::kError, "console", diverged);
  }
  // The replay's alarms are history, not news: each terminal's status line starts clean.
  clock_.mode = RunMode::kPaused;
  clock_.run_to_s = kNoValue;
  clock_.paused_by = "the rewind";
  last_advance_ = next_frame_ = Clock::now();
  if (!diverged.empty()) {
    Notify(diverged, true);
    return;
  }
  // The instructor's lines are counted on the instructor's screen only.
  const auto text = [&](bool instructor) {
    return fmt::format("rewound to {} of {} ({} input(s) replayed{}{}, {:.2f} s): new run {}; paused, Space runs",
                       branch.label, branch.parent.dir, branch.replay.size() - static_cast<size_t>(instructor_lines),
                       rejected > 0 ? fmt::format(", {} refused as before", rejected) : std::string(),
                       instructor_lines > 0 && instructor ? fmt::format(", {} instructor line(s)", instructor_lines)
                                                          : std::string(),
                       wall_s, options_.out_dir.empty() ? std::string("(no folder)") : options_.out_dir);
  };
  Notify(text(false), false, text(true));
}

void ConsoleController::ResetView() {
  // Per-run view state reset by assignment; what the operator chose (warp, layout, instructor
  // view, character set) carries over to the branch.
  UiState fresh;
  fresh.warp = ui_.warp;
  fresh.effective_warp = ui_.warp;
  fresh.focus = ui_.focus;
  fresh.lower_tab = ui_.lower_tab;
  fresh.instructor = ui_.instructor;
  fresh.show_truth = ui_.show_truth;
  fresh.chart_window = ui_.chart_window;
  fresh.utf8 = ui_.utf8;
  ui_ = fresh;
  search_ = {};
  help_open_ = false;
  dialog_ = DialogKind::kNone;
  dialog_model_ = {};
  pending_line_.clear();
  prompt_seen_.clear();
  metrics_ = {};
  last_vm_ = std::make_shared<ViewModel>();
  history_newest_id_ = 0;
  history_key_ = {SIZE_MAX, 0};
  schedule_top_ids_.clear();
  // The replay's alarms are history, not news: the status line starts clean.
  events_seen_ = live_session().events().size();
  generation_ = core_->generation();
  // Started with --from: the parent's lines become the : line's history (Up, Ctrl-R); a
  // rewind inside a session has them already.
  if (line_.history().empty()) {
    for (const std::string& l : core_->replayed_lines()) line_.AddHistory(l);
  }
}

void ConsoleController::Rewind(const std::string& line, const std::string& at) {
  if (!Permit(Request::kClock, line)) return;
  try {
    core_->Rewind(at);
  } catch (const std::invalid_argument& e) {
    LineError(line, e.what());
    return;
  }
  line_.AddHistory(line);
  line_.Close();
  SyncSession();
}

void ConsoleSession::Rewind(const std::string& at) {
  if (options_.out_dir.empty() || session_->journal() == nullptr) {
    throw std::invalid_argument("rewind needs the session's journal: start the console with a run folder (--out DIR)");
  }
  // Everything up to now into session.db, then the branch point is planned on it: a bad time
  // or an unknown mark leaves this session as it was.
  session_->journal()->Flush(*session_);
  scripting::BranchPoint branch = scripting::PlanBranch(options_.out_dir, at, "rewind");
  const std::string branch_dir = scripting::NextBranchDir(options_.out_dir);
  session_->Log(control::EventKind::kInfo, "console",
                fmt::format("rewound to {} ({}): the session goes on in {}", util::FormatClock(branch.t_s),
                            branch.label, branch_dir));
  // The parent's run folder is complete before the branch begins.
  Finish(std::chrono::duration<double>(Clock::now() - session_wall0_).count());
  engine_.reset();  // before the session it is registered with
  session_.reset();
  options_.out_dir = branch_dir;
  options_.branch = std::make_shared<const scripting::BranchPoint>(std::move(branch));
  options_.branch_procedure.clear();  // started at the first branch point: its journal replays it
  finished_ = false;
  StartSession();
}

}  // namespace tiltops::console
