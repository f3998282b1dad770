// The frame, the keys and the views of the console (operator lines, dialogs and the
// search are in console_input.cpp).
#include "console/console_controller.hpp"

#include <algorithm>
#include <utility>
#include <cmath>

#include "console/chart_view.hpp"
#include "console/layout.hpp"
#include "console/limits_view.hpp"
#include "console/panel_view.hpp"
#include "control/operator_language.hpp"

namespace tiltops::console {
namespace {

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ConsoleController::ConsoleController(const ConsoleOptions& options)
    : own_(std::make_unique<ConsoleSession>(options)),
      core_(own_.get()),
      who_{{}, {}, options.instructor ? Role::kInstructor : Role::kSolo},
      search_line_(U'/') {
  ui_.instructor = who_.role == Role::kInstructor;
  line_.set_instructor(ui_.instructor);  // Tab completes the instructor's `fault` lines
  ResetView();
  SyncSession();
}

ConsoleController::ConsoleController(ConsoleSession& session, StationIdentity who)
    : core_(&session), who_(std::move(who)), search_line_(U'/') {
  ui_.instructor = who_.role == Role::kInstructor;
  line_.set_instructor(ui_.instructor);
  ResetView();
  SyncSession();
}

ConsoleController::~ConsoleController() = default;

void ConsoleController::Message(const std::string& text, bool error) {
  message_ = text;
  message_error_ = error;
  message_time_ = Clock::now();
  dirty_ = true;
}

void ConsoleController::Reply(const ConsoleSession::Reply& r) {
  if (!r.text.empty()) Message(r.text, r.error);
}

void ConsoleController::SyncSession() {
  if (generation_ != core_->generation()) {
    ResetView();
    dirty_ = true;
  }
  const Notice& n = core_->notice();
  if (n.seq > notice_seen_) {
    notice_seen_ = n.seq;
    Message(who_.role == Role::kInstructor ? n.instructor_text : n.text, n.error);
  }
  const ClockState& c = core_->clock();
  if (ui_.mode != c.mode || ui_.warp != c.warp || ui_.paused_by != c.paused_by) dirty_ = true;  // another station's
  ui_.mode = c.mode;
  ui_.warp = c.warp;
  ui_.effective_warp = c.effective_warp;
  ui_.lagging = c.lagging;
  ui_.run_to_s = c.run_to_s;
  ui_.paused_by = c.paused_by;
  if (frames_seen_ != core_->frames()) {
    frames_seen_ = core_->frames();
    dirty_ = true;
  }
}

int ConsoleController::Finish(double wall_s, int signal) { return core_->Finish(wall_s, signal); }

ConsoleController::Clock::time_point ConsoleController::Tick(Clock::time_point now) {
  const Clock::time_point next = own_ != nullptr ? core_->Tick(now) : now;
  const long frames = frames_seen_;
  SyncSession();
  if (frames != frames_seen_ || !running()) CheckPrompt();
  WatchEvents();
  if (!message_.empty() && Seconds(now - message_time_) > kMessageLife_s) {
    message_.clear();
    dirty_ = true;
  }
  return next;
}

void ConsoleController::AdvanceTo(double t) {
  core_->AdvanceTo(t);
  SyncSession();
  CheckPrompt();
  WatchEvents();
  dirty_ = true;
}

// A schedule scrolled down stays on the commands the operator left it at (as the log and the
// history do): as the earlier ones execute and leave it, the scroll moves up by as many rows,
// until Home (scroll 0) follows the next command again.
void ConsoleController::KeepScheduleRows(const std::vector<ScheduleRow>& rows) {
  int& scroll = ui_.scroll[static_cast<size_t>(Panel::kSchedule)];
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
  const control::EventLog& log = live_session().events();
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
    // Ctrl-C as a key (raw mode): the same verdict as SIGINT; at a station it only detaches.
    if (own_ != nullptr) core_->set_interrupted();
    return kQuit;
  }
  if (dialog_ != DialogKind::kNone) return HandleDialogKey(k);
  if (help_open_) return HandleHelpKey(k);
  if (limits_open_) return HandleLimitsKey(k);
  if (line_.open() || search_line_.open()) return HandleLineKey(k);
  const KeyBinding* b = FindBinding(k, search_active());
  if (b == nullptr) return kIgnored;
  DispatchAction(b->action, k);
  SyncSession();
  return quit_ ? kQuit : kRedraw;
}

void ConsoleController::DispatchAction(Action action, int k) {
  switch (action) {
    case Action::kPauseResume:
      if (Permit(Request::kClock, running() ? "pause" : "run")) {
        Reply(core_->PauseResume(who_.user.empty() ? std::string() : who_.user + " (" + std::string(RoleName(who_.role)) + ")"));
      }
      break;
    case Action::kFaster:
      if (Permit(Request::kClock, "faster")) Reply(core_->Faster());
      break;
    case Action::kSlower:
      if (Permit(Request::kClock, "slower")) Reply(core_->Slower());
      break;
    case Action::kRunToNext:
      if (Permit(Request::kClock, "run to the next command")) Reply(core_->RunToNextCommand());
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
        RunOperatorLine(core_->engine()->FocusedView().state == scripting::ProcedureState::kPaused ? "proc resume" : "proc pause", false);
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
      if (Permit(Request::kInstruct, "the truth columns")) {
        ui_.show_truth = !ui_.show_truth;
        Message(ui_.show_truth ? "truth shown (instructor)" : "truth hidden");
      }
      break;
    case Action::kToggleInstructor:  // issue 11 (console/instructor_view.hpp)
      if (Permit(Request::kInstruct, "the Instructor panel")) {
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
  const std::vector<LimitsViewRow> rows = LimitsViewRows(*last_vm_);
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
        for (const control::Alarm& a : live_session().alarms()) {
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

void ConsoleController::Focus(Panel p) {
  ui_.focus = p;
  if (ui_.focus != Panel::kSchedule) ui_.lower_tab = ui_.focus;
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
    case key::kHome: s = p == Panel::kLog ? static_cast<int>(LogReach(live_session())) : 0; break;
    case 'G':
    case key::kEnd: s = p == Panel::kLog ? 0 : rows; break;
    default: break;
  }
  if (p == Panel::kProcedure) {
    s = std::clamp(s, -rows, rows);
  } else if (p == Panel::kLog) {
    // The log reaches back over the whole session with a journal (the view model grows with
    // the scroll), else over what memory keeps.
    s = std::clamp(s, 0, std::max(0, static_cast<int>(LogReach(live_session())) - visible));
  } else {
    s = ClampScroll(s, rows, visible);
  }
}

// --------------------------------------------------------------------------- the frame

void ConsoleController::Render(Canvas& canvas) {
  const PreparedFrame frame = PrepareFrame(canvas.width(), canvas.height());
  if (frame.vm == nullptr) return;
  FrameShown(frame, DrawFrame(frame, canvas));
}

namespace {

// Rows of the log and the history a frame holds: enough for where the operator has scrolled
// to (a search match far back) and no more, as a frame's cost must not grow with the session
// (the history is found by walking back over every routine pitch update); in steps of 32,
// so that terminals of different heights share one model.
size_t RowsFor(int scroll, int height) {
  const size_t need = static_cast<size_t>(std::max(scroll, 0)) + 2 * static_cast<size_t>(std::max(height, 1));
  return (need + 31) / 32 * 32;
}

}  // namespace

ConsoleController::PreparedFrame ConsoleController::PrepareFrame(int w, int h) {
  SyncSession();
  dirty_ = false;
  PreparedFrame f;
  f.width = w;
  f.height = h;
  if (w <= 0 || h <= 0) return f;
  f.layout = ComputeLayout(w, h, ui_.instructor && ui_.show_truth, ui_.instructor && ui_.show_instructor);
  const auto log = static_cast<size_t>(Panel::kLog), history = static_cast<size_t>(Panel::kHistory);
  ViewCache::ModelKey key;
  key.chart_columns = ChartDataColumns(f.layout.charts, ui_.utf8);
  key.log_rows = RowsFor(ui_.scroll[log], h);
  key.history_rows = RowsFor(ui_.scroll[history], h);
  key.SetView(ui_);
  // The history changes only when a command closes, which is logged (routine pitch updates
  // that execute are neither logged nor shown): rebuilt only then.
  const std::pair<size_t, size_t> hkey{live_session().events().size(), key.history_rows};
  if (hkey != history_key_) {
    const std::vector<HistoryRow>& rows = core_->view_cache().History(live_session(), hkey.first, key.history_rows);
    const int newest_id = history_newest_id_;
    history_newest_id_ = rows.empty() ? 0 : rows.front().id;
    history_key_ = hkey;
    // Scrolled down the history (newest first), the view stays on its rows as commands close.
    int& down = ui_.scroll[history];
    if (down > 0 && newest_id != 0) {
      const auto at = std::find_if(rows.begin(), rows.end(), [&](const HistoryRow& r) { return r.id == newest_id; });
      if (at != rows.end()) down += static_cast<int>(at - rows.begin());
    }
  }
  ViewCache& cache = core_->view_cache();
  f.vm = cache.Model(key);  // another terminal's, made in this pass of the host's
  if (f.vm == nullptr) {
    BuildOptions bo;
    bo.chart_columns = key.chart_columns;
    bo.log_rows = key.log_rows;
    bo.history_rows = 0;  // from the cache above
    bo.cache = &cache;    // the log's rows and the charts, shared by every terminal
    const scripting::ProcedureView pv = core_->engine()->FocusedView();  // the header's; the panel lists every procedure
    auto vm = std::make_shared<ViewModel>(BuildViewModel(live_session(), &pv, ui_, bo));
    for (const scripting::ProcedureView& v : core_->engine()->Views()) vm->procedure.all.push_back(v);
    vm->history = cache.History(live_session(), hkey.first, key.history_rows);
    f.vm = vm;
    cache.KeepModel(key, f.vm);
  }
  KeepScheduleRows(f.vm->schedule);
  f.ui = ui_;
  const CommandLine& line = search_line_.open() ? search_line_ : line_;
  if (line.open()) f.line = line;  // drawn only when open (a closed one: not copied, its history with it)
  if (dialog_ != DialogKind::kNone) f.dialog = dialog_model_;
  f.overlay.help = help_open_;
  f.overlay.help_scroll = help_scroll_;
  f.overlay.limits = limits_open_;
  f.overlay.limits_selected = limits_selected_;
  f.overlay.message = message_;
  f.overlay.message_error = message_error_;
  return f;
}

PanelMetrics ConsoleController::DrawFrame(const PreparedFrame& f, Canvas& canvas) {
  if (f.vm == nullptr || canvas.width() != f.width || canvas.height() != f.height) return {};
  ScreenOverlay overlay = f.overlay;
  overlay.line = &f.line;
  overlay.dialog = f.dialog ? &*f.dialog : nullptr;
  return DrawScreen(canvas, f.layout, *f.vm, f.ui, overlay);
}

void ConsoleController::FrameShown(const PreparedFrame& f, const PanelMetrics& metrics) {
  if (f.vm == nullptr) return;
  last_vm_ = f.vm;
  metrics_ = metrics;
  if (help_open_) help_scroll_ = metrics_.help_scroll;
}

}  // namespace tiltops::console
