// The frame, the keys and the views of the console (operator lines, dialogs and the
// search are in console_input.cpp).
#include "console/console_controller.hpp"

#include <algorithm>
#include <csignal>
#include <cmath>

#include "console/chart_view.hpp"
#include "console/layout.hpp"
#include "console/limits_view.hpp"
#include "console/panel_view.hpp"
#include "control/operator_language.hpp"
#include "persistence/journal.hpp"
#include "persistence/recorder.hpp"
#include "control/run_verdict.hpp"
#include "scripting/branch_point.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/orbit_checks.hpp"
#include "sim/opm.hpp"

namespace tiltops::console {
namespace {

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ConsoleController::ConsoleController(const ConsoleOptions& options) : options_(options), search_line_(U'/') {
  ui_.warp = std::clamp(options.warp, 1.0, 100000.0);
  ui_.instructor = options.instructor;
  line_.set_instructor(options.instructor);  // Tab completes the instructor's `fault` lines
  StartSession();
}

// The session of options_ (a new one after a rewind: console_rewind.cpp).
void ConsoleController::StartSession() {
  const ConsoleOptions& options = options_;
  const scripting::BranchPoint* branch = options.branch.get();  // issue 11
  session_wall0_ = Clock::now();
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
  ui_.effective_warp = ui_.warp;
  pacer_.Reset(ui_.warp);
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
      Message(std::string("procedure not started: ") + e.what(), true);
      engine_.reset();  // a fresh host, without the failed start
      engine_ = std::make_unique<scripting::ProcedureEngine>(*session_, eo);
    }
  }
  events_seen_ = session_->events().size();
  if (branch != nullptr) ReplayBranch(*branch);  // issue 11: console_rewind.cpp
  if (message_.empty()) {
    // The first screen says what is flown (the header keeps the scenario's name).
    const sim::Scenario& sc = session_->scenario();
    Message("scenario " + sc.name + (engine_->any_started() ? ", procedure " + engine_->View().name : std::string()) +
            ": ? for help, : for commands");
  }
  last_advance_ = next_frame_ = Clock::now();
}

ConsoleController::~ConsoleController() {
  engine_.reset();  // before the session it is registered with
}

void ConsoleController::Message(const std::string& text, bool error) {
  message_ = text;
  message_error_ = error;
  message_time_ = Clock::now();
  dirty_ = true;
}

int ConsoleController::Finish(double wall_s, int signal) {
  if (finished_) return finished_code_;
  finished_ = true;
  if (signal == 0 && quit_now_) signal = SIGINT;
  nlohmann::ordered_json extra = engine_->any_started() ? engine_->Summary() : nlohmann::ordered_json::object();
  extra["console"] = {{"operator_inputs", session_->operator_inputs().size()}, {"warp_at_exit", ui_.warp}};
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

ConsoleController::Clock::time_point ConsoleController::Tick(Clock::time_point now) {
  if (running()) {
    if (now >= next_frame_) {
      AdvanceFrame(now);
      CheckPrompt();
      dirty_ = true;
      next_frame_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kFramePeriod_s));
    }
  } else {
    last_advance_ = now;  // no catch-up after a pause
    next_frame_ = now;
    CheckPrompt();
  }
  WatchEvents();
  if (!message_.empty() && Seconds(now - message_time_) > kMessageLife_s) {
    message_.clear();
    dirty_ = true;
  }
  return next_frame_;
}

void ConsoleController::AdvanceFrame(Clock::time_point now) {
  const double wall_gap = Seconds(now - last_advance_);
  last_advance_ = now;
  control::Session& s = *session_;
  const double t0 = s.time();
  double target = t0;
  if (ui_.mode == RunMode::kRunning) target = pacer_.FrameTarget(t0, wall_gap, ui_.warp);
  if (ui_.mode == RunMode::kToNextCommand) target = std::max(t0, ui_.run_to_s);
  auto advance = [&](double t_end, double& reached) {
    const control::AdvanceResult r = s.AdvanceTo(t_end);
    reached = s.time();
    if (r.status == control::AdvanceResult::Status::kHalted) {
      ui_.mode = RunMode::kPaused;
      Message("halted: " + r.message + " (Space resumes)", false);
      return false;
    }
    if (r.status == control::AdvanceResult::Status::kFailed) {
      ui_.mode = RunMode::kPaused;
      Message("simulation failed: " + r.message, true);
      return false;
    }
    return true;
  };
  const Pacer::Outcome out = pacer_.RunFrame(t0, target, advance, [] { return Seconds(Clock::now().time_since_epoch()); });
  pacer_.FrameDone(out.t_reached - t0, wall_gap, ui_.warp, out.cut_short && ui_.mode == RunMode::kRunning);
  ui_.effective_warp = pacer_.effective_warp();
  ui_.lagging = pacer_.lagging();
  if (ui_.mode == RunMode::kToNextCommand && s.time() >= ui_.run_to_s) {
    ui_.mode = RunMode::kPaused;
    ui_.run_to_s = kNoValue;
    Message("paused after the command at " + FormatClock(s.time()) + " (n: the next one, Space: run)");
  }
}

void ConsoleController::AdvanceTo(double t) {
  while (session_->time() < t) {
    const control::AdvanceResult r = session_->AdvanceTo(t);
    if (r.status == control::AdvanceResult::Status::kFailed) break;
  }
  CheckPrompt();
  WatchEvents();
  dirty_ = true;
}

// A schedule scrolled down stays on the commands the operator left it at (as the log and the
// history do): as the earlier ones execute and leave it, the scroll moves up by as many rows,
// until Home (scroll 0) follows the next command again.
void ConsoleController::KeepScheduleRows() {
  int& scroll = ui_.scroll[static_cast<size_t>(Panel::kSchedule)];
  const std::vector<ScheduleRow>& rows = last_vm_.schedule;
  if (scroll > 0 && scroll == schedule_top_scroll_) {
    for (const int id : schedule_top_ids_) {
      const auto at = std::find_if(rows.begin(), rows.end(),
                                   [&](const ScheduleRow& r) { return r.kind == ScheduleRow::Kind::kCommand && r.id == id; });
      if (at != rows.end()) {
        scroll = std::max(1, static_cast<int>(at - rows.begin()));
        break;
      }
    }
  }
  schedule_top_ids_.clear();
  schedule_top_scroll_ = scroll;
  for (size_t i = static_cast<size_t>(std::max(scroll, 0)); i < rows.size() && schedule_top_ids_.size() < 64; ++i) {
    if (rows[i].kind == ScheduleRow::Kind::kCommand) schedule_top_ids_.push_back(rows[i].id);
  }
}

void ConsoleController::WatchEvents() {
  // What happens later to an operator's command (rejected when armed) and every new alarm
  // reaches the status line, not only the log.
  const control::EventLog& log = session_->events();
  for (long seq = std::max(static_cast<long>(events_seen_) + 1, log.first_seq()); seq <= static_cast<long>(log.size()); ++seq) {
    const control::Event& e = *log.Find(seq);
    if (e.kind == control::EventKind::kAlarm) {
      Message("ALARM " + FormatClock(e.t_s) + ": " + ScreenTimes(e.text) + " (a: ack)", true);
    }
  }
  // A log scrolled back stays on the rows the operator left it at (less's way): it moves
  // back with every event logged since, until End (or G) goes to the newest again.
  int& back = ui_.scroll[static_cast<size_t>(Panel::kLog)];
  if (back > 0 && log.size() > events_seen_) back += static_cast<int>(log.size() - events_seen_);
  events_seen_ = log.size();
}

// --------------------------------------------------------------------------- keys

HandlerResult ConsoleController::HandleKey(int k) {
  dirty_ = true;
  if (k == key::kResize) return kResize;
  if (ActionFor(k, false) == Action::kRepaint) return kResize;
  if (ActionFor(k, false) == Action::kQuitNow) {
    quit_ = true;
    quit_now_ = true;  // Ctrl-C as a key (raw mode): the same verdict as SIGINT
    return kQuit;
  }
  if (dialog_ != DialogKind::kNone) return HandleDialogKey(k);
  if (help_open_) return HandleHelpKey(k);
  if (limits_open_) return HandleLimitsKey(k);
  if (line_.open() || search_line_.open()) return HandleLineKey(k);
  const KeyBinding* b = FindBinding(k, search_active());
  if (b == nullptr) return kIgnored;
  DispatchAction(b->action, k);
  return quit_ ? kQuit : kRedraw;
}

void ConsoleController::DispatchAction(Action action, int k) {
  switch (action) {
    case Action::kPauseResume: PauseResume(); break;
    case Action::kFaster: Faster(); break;
    case Action::kSlower: Slower(); break;
    case Action::kRunToNext:
      last_advance_ = Clock::now();
      RunToNextCommand();
      break;
    case Action::kCommandLine: line_.Open(); break;
    case Action::kSearch: search_line_.Open(); break;
    case Action::kHistorySearch: line_.OpenReverseSearch(); break;
    case Action::kSearchOlder: StepSearch(+1); break;
    case Action::kSearchNewer: StepSearch(-1); break;
    case Action::kFocusNext: Focus(static_cast<Panel>((static_cast<int>(ui_.focus) + 1) % kPanelCount)); break;
    case Action::kFocusPrevious:
      Focus(static_cast<Panel>((static_cast<int>(ui_.focus) + kPanelCount - 1) % kPanelCount));
      break;
    case Action::kFocusPanel: Focus(static_cast<Panel>(k - '1')); break;
    case Action::kScroll: Scroll(k); break;
    case Action::kShowRecord: ShowRecord(); break;
    case Action::kWindowShorter: ui_.chart_window = std::max(0, ui_.chart_window - 1); break;
    case Action::kWindowLonger:
      ui_.chart_window = std::min(static_cast<int>(kChartWindows_s.size()) - 1, ui_.chart_window + 1);
      break;
    case Action::kAcknowledge: RunOperatorLine("ack", false); break;
    case Action::kProcedurePause:
      if (!procedure_active()) {
        Message("no procedure is running", true);
      } else {
        RunOperatorLine(engine_->FocusedView().state == scripting::ProcedureState::kPaused ? "proc resume" : "proc pause", false);
      }
      break;
    case Action::kProcedureStep:
      if (!procedure_active()) {
        Message("no procedure is running", true);
      } else {
        RunOperatorLine("proc step", false);
      }
      break;
    case Action::kProcedureAbort: ConfirmAbort(); break;
    case Action::kAnswerPrompt:
      prompt_seen_.clear();
      if (!PromptingView()) {
        Message("the procedure is not asking anything", true);
      } else {
        CheckPrompt();
      }
      break;
    case Action::kToggleTruth:
      if (!ui_.instructor) {
        Message("truth is for instructors only (start with tiltops --instructor)", true);
      } else {
        ui_.show_truth = !ui_.show_truth;
        Message(ui_.show_truth ? "truth shown (instructor)" : "truth hidden");
      }
      break;
    case Action::kToggleInstructor:  // issue 11 (console/instructor_view.hpp)
      if (!ui_.instructor) {
        Message("the Instructor panel is for instructors only (start with tiltops --instructor)", true);
      } else {
        ui_.show_instructor = !ui_.show_instructor;
        Message(ui_.show_instructor ? "Instructor panel shown" : "strip charts shown");
      }
      break;
    case Action::kLimits: OpenLimits(); break;
    case Action::kHelp:
      help_open_ = true;
      help_scroll_ = 0;
      break;
    case Action::kQuit: RequestQuit(); break;
    case Action::kDismiss:
      message_.clear();
      if (search_active()) {
        search_ = {};
        ui_.highlight_log_seq = -1;
        ui_.highlight_history_id = 0;
        Message("search ended");
      }
      break;
    case Action::kRepaint:
    case Action::kQuitNow: break;  // handled before any dialog (HandleKey)
  }
}

void ConsoleController::OpenLimits(const std::string& name) {
  limits_open_ = true;
  limits_selected_ = 0;
  if (const auto id = control::FindLimit(name)) limits_selected_ = static_cast<int>(*id);  // LimitTable is in LimitId order
}

HandlerResult ConsoleController::HandleLimitsKey(int k) {
  const std::vector<LimitsViewRow> rows = LimitsViewRows(last_vm_);
  const int n = static_cast<int>(rows.size());
  switch (k) {
    case key::kEscape:
    case 'q':
    case 'L': limits_open_ = false; break;
    case key::kUp:
    case 'k': --limits_selected_; break;
    case key::kDown:
    case 'j': ++limits_selected_; break;
    case key::kPageUp: limits_selected_ -= 10; break;
    case key::kPageDown: limits_selected_ += 10; break;
    case key::kHome:
    case 'g': limits_selected_ = 0; break;
    case key::kEnd:
    case 'G': limits_selected_ = n - 1; break;
    case 'a': RunOperatorLine("ack", false); break;
    case key::kEnter:
      if (limits_selected_ >= 0 && limits_selected_ < n) {
        const LimitsViewRow& r = rows[static_cast<size_t>(limits_selected_)];
        if (r.alarm_id != 0 && !r.acknowledged) {
          RunOperatorLine("ack " + std::to_string(r.alarm_id), false);
        } else {
          Message("no alarm to acknowledge on that row");
        }
        // Issue 29: an alarm that names its recovery procedure offers it (procedure_offer.cpp).
        for (const control::Alarm& a : session_->alarms()) {
          if (r.alarm_id != 0 && a.id == r.alarm_id && !a.procedure.empty()) {
            limits_open_ = false;
            OfferProcedure(a.procedure, a.text);
          }
        }
      }
      break;
    default: return kHandled;
  }
  limits_selected_ = std::clamp(limits_selected_, 0, std::max(0, n - 1));
  return kRedraw;
}

HandlerResult ConsoleController::HandleHelpKey(int k) {
  switch (k) {
    case key::kEscape:
    case 'q':
    case '?':
    case key::kF1:
    case key::kEnter: help_open_ = false; break;
    case key::kUp: --help_scroll_; break;
    case key::kDown: ++help_scroll_; break;
    case key::kPageUp: help_scroll_ -= 10; break;
    case key::kPageDown:
    case ' ': help_scroll_ += 10; break;
    case key::kHome: help_scroll_ = 0; break;
    case key::kEnd: help_scroll_ = 1000; break;
    default: return kHandled;
  }
  help_scroll_ = std::clamp(help_scroll_, 0, 1000);
  return kRedraw;
}

void ConsoleController::PauseResume() {
  if (ui_.mode == RunMode::kPaused) {
    ui_.mode = RunMode::kRunning;
    last_advance_ = Clock::now();
    pacer_.Reset(ui_.warp);
    Message("running at " + FormatWarp(ui_.warp));
  } else {
    ui_.mode = RunMode::kPaused;
    ui_.run_to_s = kNoValue;
    Message("paused at " + FormatClock(session_->time()));
  }
}

void ConsoleController::Focus(Panel p) {
  ui_.focus = p;
  if (ui_.focus != Panel::kSchedule) ui_.lower_tab = ui_.focus;
}

void ConsoleController::Faster() {
  if (ui_.mode == RunMode::kToNextCommand) return;
  const auto it = std::upper_bound(kWarpSteps.begin(), kWarpSteps.end(), ui_.warp);
  if (it != kWarpSteps.end()) {
    ui_.warp = *it;
    Message("warp " + FormatWarp(ui_.warp) + (ui_.mode == RunMode::kPaused ? " (paused: Space runs)" : ""));
  } else if (ui_.mode == RunMode::kRunning) {
    RunToNextCommand();
  }
}

void ConsoleController::Slower() {
  if (ui_.mode == RunMode::kToNextCommand) {
    ui_.mode = RunMode::kRunning;
    ui_.run_to_s = kNoValue;
    ui_.warp = kWarpSteps.back();
    Message("warp " + FormatWarp(ui_.warp));
    return;
  }
  const auto it = std::lower_bound(kWarpSteps.begin(), kWarpSteps.end(), ui_.warp);
  if (it != kWarpSteps.begin()) ui_.warp = *(it - 1);
  Message("warp " + FormatWarp(ui_.warp) + (ui_.mode == RunMode::kPaused ? " (paused: Space runs)" : ""));
}

void ConsoleController::RunToNextCommand() {
  const double t = session_->NextCommandTime();
  if (!std::isfinite(t) || t >= sim::kNever) {
    Message("no command scheduled", true);
    return;
  }
  ui_.run_to_s = std::max(t, session_->time());
  ui_.mode = RunMode::kToNextCommand;
  Message("running to the next command at " + FormatClock(ui_.run_to_s));
}

void ConsoleController::Scroll(int k) {
  const Panel p = ui_.focus;
  const auto i = static_cast<size_t>(p);
  int& s = ui_.scroll[i];
  const int rows = metrics_.rows[i], visible = metrics_.visible[i];
  const int page = std::max(1, visible - 1);
  // The log scrolls back from the newest (Up = older); the others down from the top.
  const int dir = p == Panel::kLog ? -1 : 1;
  switch (k) {
    case key::kUp: s -= dir; break;
    case key::kDown: s += dir; break;
    case key::kPageUp: s -= dir * page; break;
    case key::kPageDown: s += dir * page; break;
    case 'g':
    case key::kHome: s = p == Panel::kLog ? static_cast<int>(LogReach(*session_)) : 0; break;
    case 'G':
    case key::kEnd: s = p == Panel::kLog ? 0 : rows; break;
    default: break;
  }
  if (p == Panel::kProcedure) {
    s = std::clamp(s, -rows, rows);
  } else if (p == Panel::kLog) {
    // The log reaches back over the whole session with a journal (the view model grows with
    // the scroll), else over what memory keeps.
    s = std::clamp(s, 0, std::max(0, static_cast<int>(LogReach(*session_)) - visible));
  } else {
    s = ClampScroll(s, rows, visible);
  }
}

// --------------------------------------------------------------------------- the frame

void ConsoleController::Render(Canvas& canvas) {
  dirty_ = false;
  const int w = canvas.width(), h = canvas.height();
  if (w <= 0 || h <= 0) return;
  const Layout layout = ComputeLayout(w, h, ui_.instructor && ui_.show_truth, ui_.instructor && ui_.show_instructor);
  BuildOptions bo;
  bo.chart_columns = ChartDataColumns(layout.charts, ui_.utf8);
  // Rows enough for where the operator has scrolled to (a search match far back), and no
  // more: a frame's cost must not grow with the session (the history is found by walking
  // back over every routine pitch update).
  const auto log = static_cast<size_t>(Panel::kLog), history = static_cast<size_t>(Panel::kHistory);
  bo.log_rows = static_cast<size_t>(ui_.scroll[log]) + 2 * static_cast<size_t>(h);
  const size_t history_rows = static_cast<size_t>(ui_.scroll[history]) + 2 * static_cast<size_t>(h);
  bo.history_rows = 0;  // from the cache below
  scripting::ProcedureView pv;
  pv = engine_->FocusedView();  // issue 29: the header's; the panel lists every procedure
  last_vm_ = BuildViewModel(*session_, &pv, ui_, bo);
  for (const scripting::ProcedureView& v : engine_->Views()) last_vm_.procedure.all.push_back(v);
  // The history changes only when a command closes, which is logged (routine pitch updates
  // that execute are neither logged nor shown): rebuilt only then.
  const std::pair<size_t, size_t> key{session_->events().size(), history_rows};
  if (key != history_key_) {
    const int newest_id = history_cache_.empty() ? 0 : history_cache_.front().id;
    history_cache_ = BuildHistoryRows(*session_, history_rows);
    history_key_ = key;
    // Scrolled down the history (newest first), the view stays on its rows as commands close.
    int& down = ui_.scroll[history];
    if (down > 0 && newest_id != 0) {
      const auto at = std::find_if(history_cache_.begin(), history_cache_.end(),
                                   [&](const HistoryRow& r) { return r.id == newest_id; });
      if (at != history_cache_.end()) down += static_cast<int>(at - history_cache_.begin());
    }
  }
  last_vm_.history = history_cache_;
  KeepScheduleRows();
  ScreenOverlay overlay;
  overlay.line = search_line_.open() ? &search_line_ : &line_;
  overlay.help = help_open_;
  overlay.help_scroll = help_scroll_;
  overlay.limits = limits_open_;
  overlay.limits_selected = limits_selected_;
  overlay.dialog = dialog_ != DialogKind::kNone ? &dialog_model_ : nullptr;
  overlay.message = message_;
  overlay.message_error = message_error_;
  metrics_ = DrawScreen(canvas, layout, last_vm_, ui_, overlay);
  if (help_open_) help_scroll_ = metrics_.help_scroll;
}

}  // namespace tiltops::console
