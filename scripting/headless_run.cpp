#include "scripting/headless_run.hpp"

#include "sim/orbit_checks.hpp"
#include "sim/opm.hpp"  // issue 13

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "control/instructor_language.hpp"
#include "persistence/journal.hpp"
#include "control/operator_language.hpp"
#include "persistence/recorder.hpp"
#include "control/session.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/signal_guard.hpp"
#include "util/names.hpp"

namespace tiltops::scripting {
namespace {

// A headless run is six steps, each a function below, in this order (docs/design.md,
// "Headless runs"): PrepareBranch → LoadInputs → BuildSession → AttachOutputs →
// AttachProcedure → Fly → Report. The first five turn bad input into exit 2 before anything
// flies; Fly advances the clock and feeds the operator's lines; Report decides the verdict
// and writes the run folder.

using Clock = std::chrono::steady_clock;

// What LoadInputs read: the scenario (with --seed and --opm applied), the duration, and the
// operator's (and a branch's parent's) lines in time order.
struct Inputs {
  sim::Scenario scenario;
  double duration_s = 0.0;
  std::vector<control::TimedOperatorLine> operator_lines;
};

// The session and what flies with it, handed from step to step.
struct Flight {
  std::unique_ptr<control::Session> session;
  std::unique_ptr<ProcedureEngine> engine;  // null without a procedure (or an operator `proc run`)
  bool own_procedure = false;     // the run's own (--procedure), not only live ones (issue 29)
  std::vector<control::TimedOperatorLine> operator_lines;
  double duration_s = 0.0;
  control::AdvanceResult result;  // the last AdvanceTo's
  bool start_failed = false;      // the procedure did not start (exit 2)
  std::string start_error;
  control::RunFacts facts;        // what the verdict is decided on
  bool procedure_done() const { return own_procedure && !engine->active(); }
};

// 1. A branch runs with its parent's --answer, --opm and --instructor (issue 11), as its
// journal recorded them; the branch's own --answer values come after the parent's, so they
// win for the same key (a prompt before the branch point answered otherwise is a
// divergence, which CheckReplay reports).
RunOptions PrepareBranch(const RunOptions& given) {
  RunOptions o = given;
  if (!o.branch) return o;
  const ParentRun& p = o.branch->parent;
  if (o.opm_path.empty()) o.opm_path = p.opm_path;
  o.answers = p.answers;
  o.answers.insert(o.answers.end(), given.answers.begin(), given.answers.end());
  o.instructor = given.instructor || p.instructor;
  return o;
}

// Issue 29: the lines replayed come from one file, an operator file or an inputs.txt.
const std::string& LinesPath(const RunOptions& o) { return o.inputs_path.empty() ? o.operator_path : o.inputs_path; }

// 2. The run folder checked against the inputs (issue 26), then every input read. Throws
// std::invalid_argument naming what and where.
Inputs LoadInputs(const RunOptions& o) {
  if (!o.operator_path.empty() && !o.inputs_path.empty()) {
    throw std::invalid_argument("--operator and --inputs: give one (an inputs.txt holds the operator's lines too)");
  }
  if (!o.out_dir.empty()) {
    CheckRunFolder(o.out_dir, o.scenario_path, o.procedure_path, o.operator_path, o.opm_path,
                   o.branch ? o.branch->parent.dir : std::string(), o.inputs_path);
  }
  Inputs in;
  in.scenario = !o.scenario_source.empty()
                    ? LoadScenarioString(o.scenario_source, o.scenario_name.empty() ? "inline" : o.scenario_name)
                    : LoadScenarioFile(o.scenario_path.empty() ? DefaultScenarioPath() : o.scenario_path);
  if (o.seed) in.scenario.seed = *o.seed;
  if (!o.opm_path.empty()) {  // issue 13; the scenario's orbit model and slot stay (issue 26)
    in.scenario.orbit =
        sim::AdoptMessageOrbit(in.scenario.orbit, sim::OpmToOrbitParams(sim::LoadOpmFile(o.opm_path)), o.opm_path);
  }
  in.duration_s = std::isnan(o.duration_s) ? in.scenario.default_duration_s : o.duration_s;
  if (!(in.duration_s > 0.0)) throw std::invalid_argument("duration must be > 0");
  if (!o.operator_path.empty()) in.operator_lines = control::LoadOperatorFile(o.operator_path);
  if (!o.inputs_path.empty()) in.operator_lines = control::LoadInputsFile(o.inputs_path);  // issue 29
  if (o.branch) {
    in.operator_lines = BranchOperatorLines(*o.branch, LinesPath(o), std::move(in.operator_lines));
    if (!o.branch_procedure.empty()) {  // issue 29: first of the branch's own lines
      const auto at = in.operator_lines.begin() + static_cast<std::ptrdiff_t>(o.branch->replay.size());
      in.operator_lines.insert(at, {o.branch->t_s, BranchProcedureLine(o.branch_procedure), 0, false});
    }
  }
  return in;
}

// The procedure engine's options: headless prompts never block, except for those the
// operator file (or a branch's console parent) answers later, which wait for their line.
EngineOptions EngineOptionsFor(const RunOptions& o, const Flight& f) {
  EngineOptions eo;
  eo.instructor = o.instructor;
  eo.out_dir = o.out_dir;
  eo.answers = o.answers;
  eo.interactive = false;
  for (const control::TimedOperatorLine& l : f.operator_lines) {
    if (l.instructor) continue;  // a `fault ...` line answers nothing
    if (auto a = control::ParseAnswerLine(l.line)) eo.scheduled_answers.emplace_back(l.t_s, a->first);
  }
  if (o.branch) {  // issue 11: up to the branch point, prompts wait as the parent's did
    eo.interactive = o.branch->parent.mode == "console";
    if (!eo.interactive) {
      for (const auto& a : o.branch->parent_answers) eo.scheduled_answers.push_back(a);
    }
  }
  eo.run_end_s = f.duration_s;
  eo.halt_when_done = o.stop_when_done;
  if (o.instruction_limit > 0) eo.instruction_limit = o.instruction_limit;
  return eo;
}

// 3. The session.
Flight BuildSession(const RunOptions& o, Inputs in) {
  Flight f;
  f.duration_s = in.duration_s;
  f.operator_lines = std::move(in.operator_lines);
  f.session = std::make_unique<control::Session>(std::move(in.scenario));
  if (o.on_event) f.session->ObserveEvents(o.on_event);
  f.facts.requested_s = f.duration_s;
  f.facts.strict_operator = o.strict_operator;
  return f;
}

// 4. The run folder's files and the journal (persistence/), attached to the session.
void AttachOutputs(const RunOptions& o, control::Session& session) {
  if (o.out_dir.empty()) return;
  auto recorder = std::make_unique<persistence::Recorder>(o.out_dir);
  recorder->SetTelemetryEvery(o.telemetry_every_s);
  session.AttachRecorder(std::move(recorder));
  if (o.journal) {
    session.AttachJournal(persistence::MakeRunJournal(session, o.out_dir, "headless", o.procedure_path,
                                                      o.branch ? o.branch->parent.dir : std::string(),
                                                      o.branch ? o.branch->t_s : -1.0,  // issue 11
                                                      persistence::RunInputs{o.answers, o.opm_path, o.instructor}));
  }
}

// 5. The procedure engine, the session's procedure host (loaded and started by Fly).
// Issue 29: an operator file's `proc run NAME` starts a live procedure: the run hosts
// procedures then even without one of its own.
void AttachProcedure(const RunOptions& o, Flight& f) {
  f.own_procedure = !o.procedure_path.empty();
  const bool live = std::any_of(f.operator_lines.begin(), f.operator_lines.end(),
                                [](const control::TimedOperatorLine& l) { return control::StartsProcedure(l.line); });
  if (f.own_procedure || live) f.engine = std::make_unique<ProcedureEngine>(*f.session, EngineOptionsFor(o, f));
}

// The procedure starts after the first telemetry frame, so that it has something to read.
void StartProcedure(const RunOptions& o, Flight& f, std::ostream& log) {
  if (!f.own_procedure) return;
  f.result = f.session->AdvanceTo(0.0);
  try {
    f.engine->Start(o.procedure_path);
  } catch (const std::exception& e) {
    f.start_failed = true;
    f.start_error = e.what();
    f.session->Log(control::EventKind::kError, "session", std::string("procedure not started: ") + e.what());
    log << "tiltops run: " << e.what() << "\n";
  }
}

// At the branch point (issue 11): prompts stop waiting, the journal is flushed and the
// replay checked against the parent's.
void ReachBranchPoint(const RunOptions& o, Flight& f, std::ostream& log) {
  if (f.engine) f.engine->set_interactive(false);
  f.session->Log(control::EventKind::kInfo, "session", BranchEventText(*o.branch));
  if (control::SessionJournal* j = f.session->journal()) {
    j->Flush(*f.session);
    if (const std::string diverged = CheckReplay(*o.branch, j->path()); !diverged.empty()) {
      f.session->Log(control::EventKind::kError, "session", diverged);
      log << "tiltops run: " << diverged << "\n";
    }
  }
}

// As in the console: the operator's lines run after AdvanceTo(t) has returned, i.e. after
// everything due at t (frame, ground loop, commands, procedure wake-ups); what they make due
// at t (an answered prompt, a command for now) runs at the start of the next AdvanceTo. A
// refused line is logged, named with its file and line, and counted for the verdict.
void RunDueLines(const RunOptions& o, Flight& f, size_t& next_line, std::ostream& log) {
  while (next_line < f.operator_lines.size() && f.operator_lines[next_line].t_s <= f.session->time()) {
    const control::TimedOperatorLine& line = f.operator_lines[next_line++];
    const control::OperatorResult r = line.instructor ? control::ExecuteInstructorLine(*f.session, line.line)
                                                      : control::ExecuteOperatorLine(*f.session, line.line, f.engine ? f.engine->ControlFor(line.line) : nullptr);
    if (r.ok) continue;
    // An instructor's refused line stays out of the operator's log, as in the console.
    if (!line.instructor) f.session->Log(control::EventKind::kError, "operator", line.line + ": " + r.message);
    const bool replayed = o.branch && next_line <= o.branch->replay.size();  // issue 11: the parent's input
    const std::string where = (replayed ? o.branch->parent.db_path + " input " : LinesPath(o) + ":") +
                              std::to_string(line.line_no) + ": " + line.line + ": " + r.message;
    log << where << "\n";
    if (f.facts.rejections.empty()) f.facts.first_rejection = where;
    f.facts.rejections.push_back(where);
    ++f.facts.operator_rejected;
  }
}

// 6. The clock advances an hour at a time, stopping at every operator line and at the branch
// point, until the duration, a failed integration, a signal, a strict rejection, or (with
// --stop-when-done) the procedure's end.
void Fly(const RunOptions& o, Flight& f, std::ostream& log, const std::function<double()>& wall) {
  StartProcedure(o, f, log);
  const bool progress = o.progress && isatty(fileno(stderr));
  constexpr double kChunk_s = 3600.0;
  size_t next_line = 0;
  bool branched = false;
  f.session->SetStopCheck([] { return SignalGuard::received() != 0; });
  while (!f.start_failed && f.session->time() < f.duration_s && !(o.stop_when_done && f.procedure_done())) {
    if (SignalGuard::received() != 0) break;
    double target = std::min(f.duration_s, f.session->time() + kChunk_s);
    if (next_line < f.operator_lines.size()) target = std::min(target, f.operator_lines[next_line].t_s);
    const bool before_branch = o.branch && !branched;
    if (before_branch) target = std::min(target, o.branch->t_s);
    f.result = f.session->AdvanceTo(target);
    if (before_branch && f.session->time() >= o.branch->t_s) {
      branched = true;
      ReachBranchPoint(o, f, log);
    }
    if (f.result.status == control::AdvanceResult::Status::kFailed) break;
    if (f.result.status == control::AdvanceResult::Status::kHalted) {
      if (o.stop_when_done && f.procedure_done()) break;
      f.result = {};  // a halt for another reason: carry on
    }
    RunDueLines(o, f, next_line, log);
    if (o.strict_operator && f.facts.operator_rejected > 0) break;
    if (progress) {
      const double w = wall();
      std::fprintf(stderr, "\r  t = %6.2f d of %.2f d  (%.0fx real time)   ", f.session->time() / 86400.0,
                   f.duration_s / 86400.0, w > 0 ? f.session->time() / w : 0.0);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
}

// The facts the verdict is decided on (control/run_verdict.hpp), from the flight as it ended.
void CollectFacts(const RunOptions& o, Flight& f, const RunOutcome& out) {
  control::RunFacts& facts = f.facts;
  facts.simulated_s = out.sim_s;
  facts.signal = SignalGuard::received();
  facts.checks_failed = out.checks_failed;
  facts.procedure_state = out.procedure_state;
  facts.procedure_error = f.start_failed ? f.start_error : out.procedure_error;
  facts.procedure_errored = f.start_failed || (f.own_procedure && f.engine->errored());
  if (f.engine && !f.start_failed) {  // issue 29: a live procedure's Lua error is the run's too
    if (const std::string live_error = f.engine->live_error(); !live_error.empty()) {
      facts.procedure_errored = true;
      if (facts.procedure_error.empty()) facts.procedure_error = live_error;
    }
  }
  if (f.result.status == control::AdvanceResult::Status::kFailed) facts.simulation_error = f.result.message;
  facts.write_failure = control::WriteFailureOf(f.session->recorder());
  facts.fail_on = o.fail_on;  // issue 28: the operational record beside the checks
}

// summary.json and the rest of the run folder, with the verdict. A write that fails, even
// that of the summary itself, makes the verdict an error.
control::RunVerdict WriteRunFolder(const RunOptions& o, Flight& f, double wall_s) {
  control::Session& session = *f.session;
  control::RunFacts& facts = f.facts;
  if (facts.signal != 0) {
    session.Log(control::EventKind::kInfo, "session",
                "interrupted by " + control::SignalName(facts.signal) + "; the run folder is written");
  }
  control::RunVerdict verdict = control::DecideVerdict(facts, session);
  try {
    nlohmann::ordered_json extra = f.own_procedure || (f.engine && f.engine->any_started())
                                       ? f.engine->Summary()
                                       : nlohmann::ordered_json::object();
    if (o.branch) extra["branch"] = BranchSummary(*o.branch);  // issue 11
    session.Finish(wall_s, extra, verdict, facts);
  } catch (const std::exception& e) {
    facts.write_failure = e.what();
    verdict = control::DecideVerdict(facts);
  }
  if (const std::string late = control::WriteFailureOf(session.recorder()); facts.write_failure.empty() && !late.empty()) {
    facts.write_failure = late;  // the summary itself, or commands.csv, did not go out whole
    verdict = control::DecideVerdict(facts);
  }
  return verdict;
}

// 7. What the run comes to: the procedure's end, the verdict, the run folder written, and
// the outcome for the command line.
RunOutcome Report(const RunOptions& o, Flight& f, std::ostream& log, double wall_s) {
  RunOutcome out;
  out.wall_s = wall_s;
  out.sim_s = f.session->time();
  out.checks_failed = f.session->failed_checks();
  out.checks_passed = static_cast<int>(f.session->checks().size()) - out.checks_failed;
  if (f.own_procedure) {
    out.procedure_state = std::string(ToString(f.engine->state()));
    out.procedure_outcome = f.engine->View().outcome;  // issue 29: "finished, 1 check(s) failed"
    out.procedure_error = f.engine->error();
    out.procedure_traceback = f.engine->traceback();
    if (!out.procedure_error.empty() && !f.start_failed) {
      log << "procedure " << f.engine->name() << " " << out.procedure_state << ": " << out.procedure_error << "\n";
      if (!out.procedure_traceback.empty() && f.engine->errored()) log << out.procedure_traceback << "\n";
    }
  }
  if (f.engine) {
    if (const std::string live_error = f.engine->live_error(); !live_error.empty()) log << "procedure " << live_error << "\n";
  }
  CollectFacts(o, f, out);
  const control::RunVerdict verdict = WriteRunFolder(o, f, wall_s);
  if (!f.facts.write_failure.empty()) log << "tiltops run: " << f.facts.write_failure << "\n";
  out.exit_code = verdict.exit_code;
  out.result = verdict.result;
  out.verdict_line = verdict.line;
  out.operator_rejected = f.facts.operator_rejected;
  if (f.start_failed) {
    out.message = f.start_error;
  } else if (verdict.result == "pass") {
    out.message = "ok";
    if (f.own_procedure) out.message += ", procedure " + out.procedure_outcome;
  } else {
    out.message = verdict.reason;
    if (f.own_procedure && out.procedure_outcome != out.procedure_state) out.message += ", procedure " + out.procedure_outcome;
    if (verdict.result == "fail" && !out.procedure_error.empty()) out.message += " (" + out.procedure_error + ")";
  }
  return out;
}

}  // namespace

const std::vector<std::string>& RunFolderFiles() {
  static const std::vector<std::string> files = {"telemetry.csv", "events.csv",    "operator.txt",   "commands.csv",
                                                 "summary.json",  "session.db",    "session.db-wal", "session.db-shm",
                                                 "inputs.txt"};
  return files;
}

void CheckRunFolder(const std::string& out, const std::string& scenario, const std::string& procedure,
                    const std::string& operator_file, const std::string& opm, const std::string& parent_run,
                    const std::string& inputs_file) {
  util::CheckOutputFolder(out, "--out",
                          {{"scenario", scenario}, {"procedure", procedure}, {"--operator file", operator_file},
                           {"--opm file", opm}, {"--inputs file", inputs_file}},
                          RunFolderFiles(), parent_run);
}

RunOutcome RunHeadless(const RunOptions& given, std::ostream& log) {
  const Clock::time_point wall0 = Clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  const RunOptions o = PrepareBranch(given);
  Flight f;
  try {
    f = BuildSession(o, LoadInputs(o));
    AttachOutputs(o, *f.session);
    AttachProcedure(o, f);
  } catch (const std::invalid_argument& e) {
    RunOutcome out;
    out.exit_code = 2;
    out.message = e.what();
    log << "tiltops run: " << e.what() << "\n";
    return out;
  }
  // From the procedure's first resume on, a signal ends the run with the interrupted verdict
  // (the sandbox's hook stops whatever Lua runs; the session's stop check the stepping).
  const SignalGuard signals;
  Fly(o, f, log, wall);
  RunOutcome out = Report(o, f, log, wall());
  if (o.inspect) o.inspect(*f.session, f.engine.get());
  f.engine.reset();  // before the session it hosts procedures for
  return out;
}

}  // namespace tiltops::scripting
