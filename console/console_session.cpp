// The session a console drives (console_session.hpp): the scenario and run folder, the
// procedure, the paced clock, the verdict. A rewind's replay is in console_rewind.cpp.
#include "console/console_session.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>

#include "persistence/journal.hpp"
#include "persistence/recorder.hpp"
#include "control/run_verdict.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/orbit_checks.hpp"
#include "sim/opm.hpp"

namespace tiltops::console {
namespace {

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ConsoleSession::ConsoleSession(const ConsoleOptions& options) : options_(options) {
  clock_.warp = std::clamp(options.warp, 1.0, 100000.0);
  StartSession();
}

ConsoleSession::~ConsoleSession() {
  engine_.reset();  // before the session it is registered with
}

void ConsoleSession::Notify(const std::string& text, bool error, const std::string& instructor_text) {
  notice_.seq += 1;
  notice_.text = text;
  notice_.instructor_text = instructor_text.empty() ? text : instructor_text;
  notice_.error = error;
}

// The session of options_ (a new one after a rewind: console_rewind.cpp).
void ConsoleSession::StartSession() {
  const ConsoleOptions& options = options_;
  const scripting::BranchPoint* branch = options.branch.get();  // issue 11
  ++generation_;
  view_cache_.Clear();  // the rows and charts of the session before (a rewind's parent)
  session_wall0_ = Clock::now();
  replayed_lines_.clear();
  sim::Scenario scenario = scripting::LoadScenarioFile(options.scenario_path);
  // A branch runs with what else decided its parent (issue 11): its seed, and a headless
  // parent's --opm orbit, --answer values and --instructor (for its procedure).
  persistence::RunInputs inputs;
  inputs.instructor = options.instructor;
  if (branch != nullptr) {
    scenario.seed = branch->parent.seed;
    inputs.answers = branch->parent.answers;
    inputs.opm_path = branch->parent.opm_path;
    inputs.instructor = inputs.instructor || branch->parent.instructor;
    if (!inputs.opm_path.empty()) {  // the scenario's orbit model and slot stay (sim/orbit_checks.hpp)
      scenario.orbit = sim::AdoptMessageOrbit(scenario.orbit, sim::OpmToOrbitParams(sim::LoadOpmFile(inputs.opm_path)),
                                              inputs.opm_path);
    }
  }
  session_ = std::make_unique<control::Session>(std::move(scenario));
  if (!options.out_dir.empty()) {
    session_->AttachRecorder(std::make_unique<persistence::Recorder>(options.out_dir));
    session_->AttachJournal(persistence::MakeRunJournal(*session_, options.out_dir, "console",
                                                    options.no_procedure ? std::string() : options.procedure_path,
                                                    branch != nullptr ? branch->parent.dir : std::string(),
                                                    branch != nullptr ? branch->t_s : -1.0, inputs));
  }
  clock_.effective_warp = clock_.warp;
  pacer_.Reset(clock_.warp);
  bool noticed = false;
  // The session's procedure host, with or without a procedure of its own: `:proc run NAME`
  // starts live ones beside it (issue 29).
  scripting::EngineOptions eo;
  eo.instructor = inputs.instructor;
  eo.answers = inputs.answers;
  eo.out_dir = options.out_dir;
  eo.interactive = true;
  if (branch != nullptr) ReplayEngineOptions(*branch, eo);  // prompts as the parent had them, up to the branch
  engine_ = std::make_unique<scripting::ProcedureEngine>(*session_, eo);
  if (!options.no_procedure && !options.procedure_path.empty()) {
    // As headless: the first telemetry frame, so that the procedure starts with
    // something to read (the same order of work gives the same numbers).
    (void)session_->AdvanceTo(0.0);
    try {
      engine_->Start(options.procedure_path);
    } catch (const std::exception& e) {
      // The console still opens: the operator sees why and flies the ground loop alone.
      session_->Log(control::EventKind::kError, "console", std::string("procedure not started: ") + e.what());
      Notify(std::string("procedure not started: ") + e.what(), true);
      noticed = true;
      engine_.reset();  // a fresh host, without the failed start
      engine_ = std::make_unique<scripting::ProcedureEngine>(*session_, eo);
    }
  }
  if (branch != nullptr) {
    ReplayBranch(*branch);  // issue 11: console_rewind.cpp
    noticed = true;
  }
  if (!noticed) {
    // The first screen says what is flown (the header keeps the scenario's name).
    const sim::Scenario& sc = session_->scenario();
    Notify("scenario " + sc.name + (engine_->any_started() ? ", procedure " + engine_->View().name : std::string()) +
               ": ? for help, : for commands",
           false);
  }
  last_advance_ = next_frame_ = Clock::now();
}

int ConsoleSession::Finish(double wall_s, int signal) {
  if (finished_) return finished_code_;
  finished_ = true;
  if (signal == 0 && interrupted_) signal = SIGINT;
  nlohmann::ordered_json extra = engine_->any_started() ? engine_->Summary() : nlohmann::ordered_json::object();
  extra["console"] = {{"operator_inputs", session_->operator_inputs().size()}, {"warp_at_exit", clock_.warp}};
  if (options_.branch != nullptr) extra["branch"] = scripting::BranchSummary(*options_.branch);  // issue 11
  // The same verdict as a headless run's (issue 28): the signal, the checks, the procedure,
  // the operational record; an operator's rejected line was answered on the screen.
  control::RunFacts facts;
  facts.simulated_s = session_->time();
  facts.signal = signal;
  facts.checks_failed = session_->failed_checks();
  if (engine_->state() != scripting::ProcedureState::kNone) {
    facts.procedure_state = std::string(scripting::ToString(engine_->state()));
    facts.procedure_error = engine_->error();
    facts.procedure_errored = engine_->errored();
  }
  if (const std::string live_error = engine_->live_error(); !live_error.empty()) {  // issue 29
    facts.procedure_errored = true;
    if (facts.procedure_error.empty()) facts.procedure_error = live_error;
  }
  if (signal != 0) {
    session_->Log(control::EventKind::kInfo, "session",
                  "interrupted by " + control::SignalName(signal) + "; the run folder is written");
  }
  const control::RunVerdict verdict = control::DecideVerdict(facts, *session_);
  finished_code_ = verdict.exit_code;
  session_->Finish(wall_s, extra, verdict, facts);
  return finished_code_;
}

ConsoleSession::Clock::time_point ConsoleSession::Tick(Clock::time_point now) {
  if (running()) {
    if (now >= next_frame_) {
      AdvanceFrame(now);
      next_frame_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kFramePeriod_s));
    }
  } else {
    last_advance_ = now;  // no catch-up after a pause
    next_frame_ = now;
  }
  return next_frame_;
}

void ConsoleSession::AdvanceFrame(Clock::time_point now) {
  ++frames_;
  const double wall_gap = Seconds(now - last_advance_);
  last_advance_ = now;
  control::Session& s = *session_;
  const double t0 = s.time();
  double target = t0;
  if (clock_.mode == RunMode::kRunning) target = pacer_.FrameTarget(t0, wall_gap, clock_.warp);
  if (clock_.mode == RunMode::kToNextCommand) target = std::max(t0, clock_.run_to_s);
  auto advance = [&](double t_end, double& reached) {
    const control::AdvanceResult r = s.AdvanceTo(t_end);
    reached = s.time();
    if (r.status == control::AdvanceResult::Status::kHalted) {
      clock_.mode = RunMode::kPaused;
      clock_.paused_by = "the procedure";
      Notify("halted: " + r.message + " (Space resumes)", false);
      return false;
    }
    if (r.status == control::AdvanceResult::Status::kFailed) {
      clock_.mode = RunMode::kPaused;
      clock_.paused_by = "the simulation";
      Notify("simulation failed: " + r.message, true);
      return false;
    }
    return true;
  };
  const Pacer::Outcome out = pacer_.RunFrame(t0, target, advance, [] { return Seconds(Clock::now().time_since_epoch()); });
  pacer_.FrameDone(out.t_reached - t0, wall_gap, clock_.warp, out.cut_short && clock_.mode == RunMode::kRunning);
  clock_.effective_warp = pacer_.effective_warp();
  clock_.lagging = pacer_.lagging();
  if (clock_.mode == RunMode::kToNextCommand && s.time() >= clock_.run_to_s) {
    clock_.mode = RunMode::kPaused;
    clock_.run_to_s = kNoValue;
    Notify("paused after the command at " + FormatClock(s.time()) + " (n: the next one, Space: run)", false);
  }
}

void ConsoleSession::AdvanceTo(double t) {
  ++frames_;
  while (session_->time() < t) {
    const control::AdvanceResult r = session_->AdvanceTo(t);
    if (r.status == control::AdvanceResult::Status::kFailed) break;
  }
}

// --------------------------------------------------------------------------- the clock

ConsoleSession::Reply ConsoleSession::PauseResume(const std::string& who) {
  if (clock_.mode == RunMode::kPaused) {
    clock_.mode = RunMode::kRunning;
    clock_.paused_by.clear();
    last_advance_ = Clock::now();
    pacer_.Reset(clock_.warp);
    return {"running at " + FormatWarp(clock_.warp)};
  }
  clock_.mode = RunMode::kPaused;
  clock_.run_to_s = kNoValue;
  clock_.paused_by = who;
  return {"paused at " + FormatClock(session_->time())};
}

void ConsoleSession::Pause(const std::string& who) {
  if (clock_.mode != RunMode::kPaused) (void)PauseResume(who);
  clock_.paused_by = who;
}

ConsoleSession::Reply ConsoleSession::Faster() {
  if (clock_.mode == RunMode::kToNextCommand) return {};
  const auto it = std::upper_bound(kWarpSteps.begin(), kWarpSteps.end(), clock_.warp);
  if (it != kWarpSteps.end()) {
    clock_.warp = *it;
    return {"warp " + FormatWarp(clock_.warp) + (clock_.mode == RunMode::kPaused ? " (paused: Space runs)" : "")};
  }
  if (clock_.mode == RunMode::kRunning) return RunToNextCommand();
  return {};
}

ConsoleSession::Reply ConsoleSession::Slower() {
  if (clock_.mode == RunMode::kToNextCommand) {
    clock_.mode = RunMode::kRunning;
    clock_.run_to_s = kNoValue;
    clock_.warp = kWarpSteps.back();
    return {"warp " + FormatWarp(clock_.warp)};
  }
  const auto it = std::lower_bound(kWarpSteps.begin(), kWarpSteps.end(), clock_.warp);
  if (it != kWarpSteps.begin()) clock_.warp = *(it - 1);
  return {"warp " + FormatWarp(clock_.warp) + (clock_.mode == RunMode::kPaused ? " (paused: Space runs)" : "")};
}

ConsoleSession::Reply ConsoleSession::SetWarp(double warp) {
  clock_.warp = std::clamp(warp, 1.0, 100000.0);
  if (clock_.mode == RunMode::kToNextCommand) clock_.mode = RunMode::kRunning;
  return {"warp " + FormatWarp(clock_.warp) + (clock_.mode == RunMode::kPaused ? " (paused: Space runs)" : "")};
}

ConsoleSession::Reply ConsoleSession::RunToNextCommand() {
  const double t = session_->NextCommandTime();
  if (!std::isfinite(t) || t >= sim::kNever) return {"no command scheduled", true};
  last_advance_ = Clock::now();
  clock_.run_to_s = std::max(t, session_->time());
  clock_.mode = RunMode::kToNextCommand;
  clock_.paused_by.clear();
  return {"running to the next command at " + FormatClock(clock_.run_to_s)};
}

}  // namespace tiltops::console
