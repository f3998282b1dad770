// One terminal's console without the terminal: its view state (focus, scrolls, dialogs,
// the : line, the `/` search, the status line) over a ConsoleSession (console_session.hpp:
// the Session, its procedure and its clock), the keys dispatched through the action table
// (key_bindings.hpp), operator lines through the one command path (control/operator_language:
// recorded in operator.txt with their simulated time, so `tiltops run --operator` replays the
// session), and one frame rendered into a Canvas. Every input that reaches the session is
// first held against the terminal's role (station_role.hpp): refused, it is shown here and
// logged with who asked. console_app.cpp runs one in a terminal, owning its session; the
// station host (station/) runs one per attached station over one shared session; tests and
// the benchmark drive it directly.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "console/canvas.hpp"
#include "console/command_line.hpp"
#include "console/console_app.hpp"
#include "console/console_session.hpp"
#include "console/dialog_view.hpp"
#include "console/key_bindings.hpp"
#include "console/keys.hpp"
#include "console/layout.hpp"
#include "console/screen_view.hpp"
#include "console/station_role.hpp"
#include "console/view_model.hpp"
#include "control/session.hpp"
#include "scripting/branch_point.hpp"
#include "scripting/procedure_engine.hpp"

namespace tiltops::console {

// The NAME of "→ procedure NAME" in an alarm's text, or "" (console/procedure_offer.cpp).
std::string SuggestedProcedureIn(const std::string& text);

class ConsoleController {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kFramePeriod_s = ConsoleSession::kFramePeriod_s;
  static constexpr double kMessageLife_s = 8.0;

  enum class DialogKind { kNone, kConfirmCommand, kConfirmQuit, kConfirmAbort, kPrompt, kRecord, kOfferProcedure };

  // The console alone at its terminal: it owns its session (ConsoleSession(options)) and
  // drives its clock; the role is the instructor's with options.instructor, else kSolo.
  explicit ConsoleController(const ConsoleOptions& options);
  // A station's view of a shared session that its host drives (Tick does not advance it);
  // q detaches the station (quit()), the session goes on.
  ConsoleController(ConsoleSession& session, StationIdentity who);
  ~ConsoleController();
  ConsoleController(const ConsoleController&) = delete;
  ConsoleController& operator=(const ConsoleController&) = delete;

  // One key (keys.hpp). kResize in the result: the terminal must be repainted in full.
  HandlerResult HandleKey(int key);
  // Between keys: advances a running clock by one frame (when due, and only the console that
  // owns its session), opens a procedure's prompt, expires the status message. Returns when
  // the next frame is due.
  Clock::time_point Tick(Clock::time_point now);
  // The whole screen for this frame (the canvas's size is the terminal's): PrepareFrame,
  // DrawFrame and FrameShown in one.
  void Render(Canvas& canvas);

  // A frame in two halves (issue 29: a station host draws its stations' screens on a thread
  // of their own). PrepareFrame reads the session, on the session's thread; what it returns
  // holds everything the frame shows, so DrawFrame can draw it on any thread; FrameShown
  // tells this view that its terminal now shows that frame (Enter picks from its rows).
  struct PreparedFrame {
    int width = 0, height = 0;
    Layout layout;
    std::shared_ptr<const ViewModel> vm;
    UiState ui;
    CommandLine line;                   // the : line or the / prompt, as typed so far
    std::optional<DialogModel> dialog;  // the open dialog's
    ScreenOverlay overlay;              // pointers to line and dialog set by DrawFrame
  };
  PreparedFrame PrepareFrame(int width, int height);
  static PanelMetrics DrawFrame(const PreparedFrame& frame, Canvas& canvas);
  void FrameShown(const PreparedFrame& frame, const PanelMetrics& metrics);
  // Writes the run folder (once), with the verdict of a console session: `signal` (SIGINT,
  // SIGTERM, SIGHUP; 0 none) makes it "interrupted", as in a headless run. Returns the exit
  // code that summary.json's "exit_code" says (control/run_verdict.hpp); later calls return it again.
  int Finish(double wall_s, int signal = 0);

  bool quit() const { return quit_; }
  bool running() const { return core_->running(); }
  bool dirty() const { return dirty_; }
  void set_utf8(bool utf8) { ui_.utf8 = utf8; }

  // --- what tests look at ---
  const UiState& ui() const { return ui_; }
  const StationIdentity& identity() const { return who_; }
  const control::Session& session() const { return core_->session(); }
  const scripting::ProcedureEngine* engine() const { return core_->engine(); }
  const CommandLine& line() const { return line_; }
  const CommandLine& search_line() const { return search_line_; }
  const PanelMetrics& metrics() const { return metrics_; }
  bool help_open() const { return help_open_; }
  bool limits_open() const { return limits_open_; }
  DialogKind dialog() const { return dialog_; }
  const DialogModel& dialog_model() const { return dialog_model_; }
  const std::string& message() const { return message_; }
  bool message_error() const { return message_error_; }
  bool search_active() const { return !search_.pattern.empty(); }
  const std::string& search_pattern() const { return search_.pattern; }
  // Advances the simulated clock to t (tests, the benchmark), as frames would.
  void AdvanceTo(double t);
  // Issue 11: the run folder and options of the session now flown (a rewind changes them).
  const ConsoleOptions& options() const { return core_->options(); }
  // Issue 29: the session this console drives, for the stations its host attaches to it.
  ConsoleSession& shared_session() { return *core_; }
  // The console hosts stations: its user is named as theirs are (station "host").
  void set_host(const std::string& user) {
    who_.user = user;
    who_.station = "host";
  }

 private:
  struct Search {
    std::string pattern;  // empty: no search
    Panel panel = Panel::kLog;
    long log_seq = -1;    // the match shown (log)
    int history_id = 0;   // (history)
  };

  control::Session& live_session() { return core_->session(); }
  // Issue 11 (console_rewind.cpp): the `rewind TIME|MARK` console word; what a rewind resets
  // of the view.
  void Rewind(const std::string& line, const std::string& at);
  void ResetView();
  // Follows the session: a new one after a rewind (ResetView), its newest notice, its clock.
  void SyncSession();
  // True when this terminal's role allows r; else refuses `what` on the status line and logs
  // the refusal with the user and the station (console_input.cpp).
  bool Permit(Request r, const std::string& what);
  void Reply(const ConsoleSession::Reply& r);
  void DispatchAction(Action action, int key);
  HandlerResult HandleDialogKey(int k);
  HandlerResult HandleHelpKey(int k);
  HandlerResult HandleLimitsKey(int k);  // issue 28
  void OpenLimits(const std::string& name = {});
  HandlerResult HandleLineKey(int k);
  void Scroll(int k);
  void Focus(Panel p);
  // An operator line: console words (help, quit, warp, window) here; proc abort and
  // hazardous commands after a confirmation; everything else through the language.
  void SubmitLine(const std::string& line, bool from_line);
  void RunOperatorLine(const std::string& line, bool from_line);
  void RunInstructorLine(const std::string& line, bool from_line);  // instructor_input.cpp
  bool ConsoleCommand(const std::string& line);
  void LineError(const std::string& line, const std::string& error);
  void ConfirmAbort();
  void CheckPrompt();
  void AnswerPrompt(const std::string& answer);
  void RequestQuit();
  void ShowRecord();
  void StartSearch(const std::string& pattern);
  void StepSearch(int direction);  // +1 older, -1 newer
  // The match from row `from` on (direction 0: towards older, the row itself included);
  // from -2: the row next to the current match.
  void StepSearch(int direction, long from);
  void WatchEvents();              // alarms and late rejections onto the status line
  void Message(const std::string& text, bool error = false);
  bool procedure_active() const { return core_->procedure_active(); }
  // Issue 29 (console/procedure_offer.cpp): the procedure with an open prompt, if any; the
  // alarm's suggested procedure offered ("start pivot_anomaly? y/n"; y runs `proc run NAME`).
  std::optional<scripting::ProcedureView> PromptingView() const;
  void OfferProcedure(const std::string& name, const std::string& alarm_text);
  std::string offered_procedure_;

  std::unique_ptr<ConsoleSession> own_;  // the lone console's session; null at a station
  ConsoleSession* core_;
  StationIdentity who_;
  int generation_ = 0;    // the session's generation this view was built for
  long notice_seen_ = 0;  // the session's notices shown
  long frames_seen_ = -1; // the session's frames drawn
  UiState ui_;
  CommandLine line_;          // the : line
  CommandLine search_line_;   // the / prompt (its own history)
  Search search_;
  bool help_open_ = false;
  int help_scroll_ = 0;
  bool limits_open_ = false;  // issue 28: the Limits view
  int limits_selected_ = 0;
  DialogKind dialog_ = DialogKind::kNone;
  DialogModel dialog_model_;
  std::string pending_line_;
  bool pending_from_line_ = false;
  std::string prompt_seen_;  // the prompt the operator put aside with Esc (key + text)
  std::string message_;
  bool message_error_ = false;
  Clock::time_point message_time_{};
  bool quit_ = false;
  bool dirty_ = true;
  size_t events_seen_ = 0;
  // The last frame: rows per panel (scroll limits), the rows drawn (Enter shows one).
  PanelMetrics metrics_;
  std::shared_ptr<const ViewModel> last_vm_ = std::make_shared<ViewModel>();  // the frame shown
  int history_newest_id_ = 0;  // the newest closed command the history showed (0 none)
  std::pair<size_t, size_t> history_key_{SIZE_MAX, 0};  // events logged, rows
  // A scrolled schedule stays on its commands as earlier ones execute: the ids shown from
  // its top row down at the last frame (KeepScheduleRows).
  std::vector<int> schedule_top_ids_;
  int schedule_top_scroll_ = 0;  // the scroll they were taken at (a key that scrolls changes it)
  void KeepScheduleRows(const std::vector<ScheduleRow>& rows);
};

}  // namespace tiltops::console
