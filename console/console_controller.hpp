// The console without its terminal: one Session (and the procedure engine) advanced by
// wall time × warp between frames, the operator's keys dispatched through the action
// table (key_bindings.hpp), operator lines through the one command path
// (control/operator_language: recorded in operator.txt with their simulated time, so
// `tiltops run --operator` replays the session), dialogs, the `/` search, and one frame
// rendered into a Canvas. console_app.cpp runs it in a terminal; tests and the benchmark
// drive it directly.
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
#include "console/dialog_view.hpp"
#include "console/key_bindings.hpp"
#include "console/keys.hpp"
#include "console/pacing.hpp"
#include "console/screen_view.hpp"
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
  static constexpr double kFramePeriod_s = 1.0 / 20.0;  // 20 frames per second while running
  static constexpr double kMessageLife_s = 8.0;

  enum class DialogKind { kNone, kConfirmCommand, kConfirmQuit, kConfirmAbort, kPrompt, kRecord, kOfferProcedure };

  // Loads the scenario, attaches the run folder (options.out_dir, none when empty) and
  // starts the procedure (a procedure that does not start is reported, not fatal).
  explicit ConsoleController(const ConsoleOptions& options);
  ~ConsoleController();
  ConsoleController(const ConsoleController&) = delete;
  ConsoleController& operator=(const ConsoleController&) = delete;

  // One key (keys.hpp). kResize in the result: the terminal must be repainted in full.
  HandlerResult HandleKey(int key);
  // Between keys: advances a running clock by one frame (when due), opens a procedure's
  // prompt, expires the status message. Returns when the next frame is due.
  Clock::time_point Tick(Clock::time_point now);
  // The whole screen for this frame (the canvas's size is the terminal's).
  void Render(Canvas& canvas);
  // Writes the run folder (once), with the verdict of a console session: `signal` (SIGINT,
  // SIGTERM, SIGHUP; 0 none) makes it "interrupted", as in a headless run. Returns the exit
  // code that summary.json's "exit_code" says (control/run_verdict.hpp); later calls return it again.
  int Finish(double wall_s, int signal = 0);

  bool quit() const { return quit_; }
  bool running() const { return ui_.mode != RunMode::kPaused; }
  bool dirty() const { return dirty_; }
  void set_utf8(bool utf8) { ui_.utf8 = utf8; }

  // --- what tests look at ---
  const UiState& ui() const { return ui_; }
  const control::Session& session() const { return *session_; }
  const scripting::ProcedureEngine* engine() const { return engine_.get(); }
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
  const ConsoleOptions& options() const { return options_; }

 private:
  struct Search {
    std::string pattern;  // empty: no search
    Panel panel = Panel::kLog;
    long log_seq = -1;    // the match shown (log)
    int history_id = 0;   // (history)
  };

  void StartSession();
  // Issue 11 (console_rewind.cpp): the replay of a branch's parent inputs, frame-free; the
  // `rewind TIME|MARK` console word; what a rewind resets of the view.
  static void ReplayEngineOptions(const scripting::BranchPoint& branch, scripting::EngineOptions& eo);
  void ReplayBranch(const scripting::BranchPoint& branch);
  void AdvanceSessionTo(double t);
  void Rewind(const std::string& line, const std::string& at);
  void ResetView();
  void AdvanceFrame(Clock::time_point now);
  void DispatchAction(Action action, int key);
  HandlerResult HandleDialogKey(int k);
  HandlerResult HandleHelpKey(int k);
  HandlerResult HandleLimitsKey(int k);  // issue 28
  void OpenLimits(const std::string& name = {});
  HandlerResult HandleLineKey(int k);
  void Scroll(int k);
  void Faster();
  void Slower();
  void PauseResume();
  void RunToNextCommand();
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
  bool procedure_active() const { return engine_ != nullptr && engine_->any_active(); }
  // Issue 29 (console/procedure_offer.cpp): the procedure with an open prompt, if any; the
  // alarm's suggested procedure offered ("start pivot_anomaly? y/n"; y runs `proc run NAME`).
  std::optional<scripting::ProcedureView> PromptingView() const;
  void OfferProcedure(const std::string& name, const std::string& alarm_text);
  std::string offered_procedure_;

  ConsoleOptions options_;
  std::unique_ptr<control::Session> session_;
  std::unique_ptr<scripting::ProcedureEngine> engine_;
  UiState ui_;
  Pacer pacer_;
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
  bool finished_ = false;
  int finished_code_ = 0;  // the verdict's exit code (Finish)
  bool quit_now_ = false;  // Ctrl-C read as a key: "interrupted" by SIGINT, as the signal would
  Clock::time_point last_advance_{}, next_frame_{};
  Clock::time_point session_wall0_{};  // when this session (or branch) started
  size_t events_seen_ = 0;
  // The last frame: rows per panel (scroll limits), the rows drawn (Enter shows one).
  PanelMetrics metrics_;
  ViewModel last_vm_;
  std::vector<HistoryRow> history_cache_;
  std::pair<size_t, size_t> history_key_{SIZE_MAX, 0};  // events logged, rows
  // A scrolled schedule stays on its commands as earlier ones execute: the ids shown from
  // its top row down at the last frame (KeepScheduleRows).
  std::vector<int> schedule_top_ids_;
  int schedule_top_scroll_ = 0;  // the scroll they were taken at (a key that scrolls changes it)
  void KeepScheduleRows();
};

}  // namespace tiltops::console
