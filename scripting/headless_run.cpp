#include "scripting/headless_run.hpp"

#include "sim/orbit_checks.hpp"
#include "sim/opm.hpp"  // issue 13

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "control/instructor_language.hpp"
#include "control/journal.hpp"
#include "control/operator_language.hpp"
#include "control/recorder.hpp"
#include "control/session.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/signal_guard.hpp"
#include "util/names.hpp"

namespace tiltops::scripting {
namespace {

// A branch runs with its parent's --answer, --opm and --instructor (issue 11), as its journal
// recorded them; the branch's own --answer values come after the parent's, so they win for
// the same key (a prompt before the branch point answered otherwise is a divergence, which
// CheckReplay reports).
RunOptions WithParentInputs(const RunOptions& given) {
  RunOptions o = given;
  if (!o.branch) return o;
  const ParentRun& p = o.branch->parent;
  if (o.opm_path.empty()) o.opm_path = p.opm_path;
  o.answers = p.answers;
  o.answers.insert(o.answers.end(), given.answers.begin(), given.answers.end());
  o.instructor = given.instructor || p.instructor;
  return o;
}

}  // namespace

const std::vector<std::string>& RunFolderFiles() {
  static const std::vector<std::string> files = {"telemetry.csv", "events.csv",    "operator.txt",   "commands.csv",
                                                 "summary.json",  "session.db",    "session.db-wal", "session.db-shm"};
  return files;
}

void CheckRunFolder(const std::string& out, const std::string& scenario, const std::string& procedure,
                    const std::string& operator_file, const std::string& opm, const std::string& parent_run) {
  util::CheckOutputFolder(out, "--out",
                          {{"scenario", scenario}, {"procedure", procedure}, {"--operator file", operator_file},
                           {"--opm file", opm}},
                          RunFolderFiles(), parent_run);
}

RunOutcome RunHeadless(const RunOptions& given, std::ostream& log) {
  const RunOptions o = WithParentInputs(given);
  RunOutcome out;
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  std::unique_ptr<control::Session> session;
  std::unique_ptr<ProcedureEngine> engine;
  std::vector<control::TimedOperatorLine> operator_lines;
  double duration = 0.0;
  try {
    if (!o.out_dir.empty()) {
      CheckRunFolder(o.out_dir, o.scenario_path, o.procedure_path, o.operator_path, o.opm_path,
                     o.branch ? o.branch->parent.dir : std::string());  // issue 26
    }
    sim::Scenario scenario =
        !o.scenario_source.empty()
            ? LoadScenarioString(o.scenario_source, o.scenario_name.empty() ? "inline" : o.scenario_name)
            : LoadScenarioFile(o.scenario_path.empty() ? DefaultScenarioPath() : o.scenario_path);
    if (o.seed) scenario.seed = *o.seed;
    if (!o.opm_path.empty()) {  // issue 13; the scenario's orbit model and slot stay (issue 26)
      scenario.orbit = sim::AdoptMessageOrbit(scenario.orbit, sim::OpmToOrbitParams(sim::LoadOpmFile(o.opm_path)), o.opm_path);
    }
    duration = std::isnan(o.duration_s) ? scenario.default_duration_s : o.duration_s;
    if (!(duration > 0.0)) throw std::invalid_argument("duration must be > 0");
    if (!o.operator_path.empty()) operator_lines = control::LoadOperatorFile(o.operator_path);
    if (o.branch) operator_lines = BranchOperatorLines(*o.branch, o.operator_path, std::move(operator_lines));  // issue 11
    session = std::make_unique<control::Session>(std::move(scenario));
    if (o.on_event) session->ObserveEvents(o.on_event);
    if (!o.out_dir.empty()) {
      auto recorder = std::make_unique<control::Recorder>(o.out_dir);
      recorder->SetTelemetryEvery(o.telemetry_every_s);
      session->AttachRecorder(std::move(recorder));
      if (o.journal) {
        session->AttachJournal(control::MakeRunJournal(*session, o.out_dir, "headless", o.procedure_path,
                                                       o.branch ? o.branch->parent.dir : std::string(),
                                                       o.branch ? o.branch->t_s : -1.0,  // issue 11
                                                       control::RunInputs{o.answers, o.opm_path, o.instructor}));
      }
    }
    // Issue 29: an operator file's `proc run NAME` starts a live procedure: the run hosts
    // procedures then even without one of its own.
    const bool live = std::any_of(operator_lines.begin(), operator_lines.end(),
                                  [](const control::TimedOperatorLine& l) { return control::StartsProcedure(l.line); });
    if (!o.procedure_path.empty() || live) {
      EngineOptions eo;
      eo.instructor = o.instructor;
      eo.out_dir = o.out_dir;
      eo.answers = o.answers;
      eo.interactive = false;  // headless prompts never block, except for the operator file's answers:
      for (const control::TimedOperatorLine& l : operator_lines) {
        // a prompt the file answers later waits for its line, as it did in the console
        if (auto a = control::ParseAnswerLine(l.line)) eo.scheduled_answers.emplace_back(l.t_s, a->first);
      }
      if (o.branch) {  // issue 11: up to the branch point, prompts wait as the parent's did
        eo.interactive = o.branch->parent.mode == "console";
        if (!eo.interactive) {
          for (const auto& a : o.branch->parent_answers) eo.scheduled_answers.push_back(a);
        }
      }
      eo.run_end_s = duration;
      eo.halt_when_done = o.stop_when_done;
      if (o.instruction_limit > 0) eo.instruction_limit = o.instruction_limit;
      engine = std::make_unique<ProcedureEngine>(*session, eo);  // the session's procedure host
    }
  } catch (const std::invalid_argument& e) {
    out.exit_code = 2;
    out.message = e.what();
    log << "tiltops run: " << e.what() << "\n";
    return out;
  }

  control::AdvanceResult result;
  bool start_failed = false;
  // From the procedure's first resume on, a signal ends the run with the interrupted verdict
  // (the sandbox's hook stops whatever Lua runs; the session's stop check the stepping).
  const SignalGuard signals;
  const bool own_procedure = engine && !o.procedure_path.empty();
  if (own_procedure) {
    // The first telemetry frame, so that the procedure starts with something to read.
    result = session->AdvanceTo(0.0);
    try {
      engine->Start(o.procedure_path);
    } catch (const std::exception& e) {
      start_failed = true;
      out.exit_code = 2;
      out.message = e.what();
      session->Log(control::EventKind::kError, "session", std::string("procedure not started: ") + e.what());
      log << "tiltops run: " << e.what() << "\n";
    }
  }
  auto procedure_done = [&] { return own_procedure && !engine->active(); };

  const bool progress = o.progress && isatty(fileno(stderr));
  size_t next_line = 0;
  bool branched = false;  // issue 11
  const double chunk = 3600.0;
  session->SetStopCheck([] { return SignalGuard::received() != 0; });
  control::RunFacts facts;
  facts.requested_s = duration;
  facts.strict_operator = o.strict_operator;
  while (!start_failed && session->time() < duration && !(o.stop_when_done && procedure_done())) {
    if (SignalGuard::received() != 0) break;
    double target = std::min(duration, session->time() + chunk);
    if (next_line < operator_lines.size()) target = std::min(target, operator_lines[next_line].t_s);
    const bool before_branch = o.branch && !branched;  // issue 11: stop at the branch point
    if (before_branch) target = std::min(target, o.branch->t_s);
    result = session->AdvanceTo(target);
    if (before_branch && session->time() >= o.branch->t_s) {
      branched = true;
      if (engine) engine->set_interactive(false);
      session->Log(control::EventKind::kInfo, "session", BranchEventText(*o.branch));
      if (control::Journal* j = session->journal()) {
        j->Flush(*session);
        if (const std::string diverged = CheckReplay(*o.branch, j->path()); !diverged.empty()) {
          session->Log(control::EventKind::kError, "session", diverged);
          log << "tiltops run: " << diverged << "\n";
        }
      }
    }
    if (result.status == control::AdvanceResult::Status::kFailed) break;
    if (result.status == control::AdvanceResult::Status::kHalted) {
      if (o.stop_when_done && procedure_done()) break;
      result = {};  // a halt for another reason: carry on
    }
    // As in the console: the operator's lines run after AdvanceTo(t) has returned, i.e. after
    // everything due at t (frame, ground loop, commands, procedure wake-ups); what they make
    // due at t (an answered prompt, a command for now) runs at the start of the next AdvanceTo.
    while (next_line < operator_lines.size() && operator_lines[next_line].t_s <= session->time()) {
      const control::TimedOperatorLine& line = operator_lines[next_line++];
      const control::OperatorResult r = line.instructor ? control::ExecuteInstructorLine(*session, line.line)
                                                        : control::ExecuteOperatorLine(*session, line.line, engine ? engine->ControlFor(line.line) : nullptr);
      if (r.ok) continue;
      session->Log(control::EventKind::kError, "operator", line.line + ": " + r.message);
      const bool replayed = o.branch && next_line <= o.branch->replay.size();  // issue 11: the parent's input
      const std::string where = (replayed ? o.branch->parent.db_path + " input " : o.operator_path + ":") +
                                std::to_string(line.line_no) + ": " + line.line + ": " + r.message;
      log << where << "\n";
      if (facts.rejections.empty()) facts.first_rejection = where;
      facts.rejections.push_back(where);
      ++facts.operator_rejected;
    }
    if (o.strict_operator && facts.operator_rejected > 0) break;
    if (progress) {
      const double w = wall();
      std::fprintf(stderr, "\r  t = %6.2f d of %.2f d  (%.0fx real time)   ", session->time() / 86400.0,
                   duration / 86400.0, w > 0 ? session->time() / w : 0.0);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  out.wall_s = wall();
  out.sim_s = session->time();
  out.checks_failed = session->failed_checks();
  out.checks_passed = static_cast<int>(session->checks().size()) - out.checks_failed;
  if (own_procedure) {
    out.procedure_state = std::string(ToString(engine->state()));
    out.procedure_outcome = engine->View().outcome;  // issue 29: "finished, 1 check(s) failed"
    out.procedure_error = engine->error();
    out.procedure_traceback = engine->traceback();
    if (!out.procedure_error.empty() && !start_failed) {
      log << "procedure " << engine->name() << " " << out.procedure_state << ": " << out.procedure_error << "\n";
      if (!out.procedure_traceback.empty() && engine->errored()) log << out.procedure_traceback << "\n";
    }
  }
  facts.simulated_s = out.sim_s;
  facts.signal = SignalGuard::received();
  facts.checks_failed = out.checks_failed;
  facts.procedure_state = out.procedure_state;
  facts.procedure_error = start_failed ? out.message : out.procedure_error;
  facts.procedure_errored = start_failed || (own_procedure && engine->errored());
  if (engine && !start_failed) {  // issue 29: a live procedure's Lua error is the run's too
    if (const std::string live_error = engine->live_error(); !live_error.empty()) {
      facts.procedure_errored = true;
      if (facts.procedure_error.empty()) facts.procedure_error = live_error;
      log << "procedure " << live_error << "\n";
    }
  }
  if (result.status == control::AdvanceResult::Status::kFailed) facts.simulation_error = result.message;
  facts.write_failure = control::WriteFailureOf(session->recorder());
  if (facts.signal != 0) {
    session->Log(control::EventKind::kInfo, "session",
                 "interrupted by " + control::SignalName(facts.signal) + "; the run folder is written");
  }
  facts.fail_on = o.fail_on;  // issue 28: the operational record beside the checks
  control::RunVerdict verdict = control::DecideVerdict(facts, *session);
  try {
    nlohmann::ordered_json extra =
        own_procedure || (engine && engine->any_started()) ? engine->Summary() : nlohmann::ordered_json::object();
    if (o.branch) extra["branch"] = BranchSummary(*o.branch);  // issue 11
    session->Finish(out.wall_s, extra, verdict, facts);
  } catch (const std::exception& e) {
    facts.write_failure = e.what();
    verdict = control::DecideVerdict(facts);
  }
  if (const std::string late = control::WriteFailureOf(session->recorder()); facts.write_failure.empty() && !late.empty()) {
    facts.write_failure = late;  // the summary itself, or commands.csv, did not go out whole
    verdict = control::DecideVerdict(facts);
  }
  if (!facts.write_failure.empty()) log << "tiltops run: " << facts.write_failure << "\n";
  out.exit_code = verdict.exit_code;
  out.result = verdict.result;
  out.verdict_line = verdict.line;
  out.operator_rejected = facts.operator_rejected;
  if (verdict.result == "pass") {
    out.message = "ok";
    if (own_procedure) out.message += ", procedure " + out.procedure_outcome;
  } else if (!start_failed) {
    out.message = verdict.reason;
    if (own_procedure && out.procedure_outcome != out.procedure_state) out.message += ", procedure " + out.procedure_outcome;
    if (verdict.result == "fail" && !out.procedure_error.empty()) out.message += " (" + out.procedure_error + ")";
  }
  if (o.inspect) o.inspect(*session, engine.get());
  engine.reset();  // before the session it hosts procedures for
  return out;
}

}  // namespace tiltops::scripting
