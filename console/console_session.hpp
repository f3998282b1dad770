// The session-driving part of the console (issue 29): one Session and its procedure engine,
// the clock they run on (paused, running at a warp, running to the next command: wall time ×
// warp between frames, paced by pacing.hpp), the run folder and its verdict, a rewind to a
// new branch. It knows no terminal: every terminal that shows the session (the console's
// own, each attached station's) is a ConsoleController over it, with its own view state.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "console/console_app.hpp"
#include "console/pacing.hpp"
#include "console/view_cache.hpp"
#include "console/view_model.hpp"
#include "control/session.hpp"
#include "scripting/branch_point.hpp"
#include "scripting/procedure_engine.hpp"

namespace tiltops::console {

// The clock every terminal shows in its header; who paused it ("alice (instructor)"), when
// the session has stations.
struct ClockState {
  RunMode mode = RunMode::kRunning;
  double warp = 60.0;
  double effective_warp = 60.0;
  bool lagging = false;
  double run_to_s = kNoValue;
  std::string paused_by;
};

// News for every terminal (a halt, a failed integration, a rewind): the latest, numbered, so
// that each terminal shows it once. `instructor_text` replaces `text` on an instructor's screen.
struct Notice {
  long seq = 0;
  std::string text, instructor_text;
  bool error = false;
};

class ConsoleSession {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kFramePeriod_s = 1.0 / 20.0;  // 20 frames per second while running

  // Loads the scenario, attaches the run folder (options.out_dir, none when empty) and
  // starts the procedure (a procedure that does not start is a notice, not fatal).
  explicit ConsoleSession(const ConsoleOptions& options);
  ~ConsoleSession();
  ConsoleSession(const ConsoleSession&) = delete;
  ConsoleSession& operator=(const ConsoleSession&) = delete;

  // Advances a running clock by one frame when it is due. Returns when the next is due.
  Clock::time_point Tick(Clock::time_point now);
  // Advances the simulated clock to t (tests, the benchmark), as frames would.
  void AdvanceTo(double t);
  // Writes the run folder (once) with the verdict of a console session: `signal` (SIGINT,
  // SIGTERM, SIGHUP; 0 none) makes it "interrupted". Returns summary.json's exit code.
  int Finish(double wall_s, int signal = 0);
  // Ctrl-C read as a key: Finish's verdict is SIGINT's.
  void set_interrupted() { interrupted_ = true; }

  // --- the clock; each answers the terminal that asked ---
  struct Reply {
    std::string text;
    bool error = false;
  };
  Reply PauseResume(const std::string& who);
  void Pause(const std::string& who);  // paused (by who), whatever it was  // who: "alice (instructor)"; "" at a lone console
  Reply Faster();
  Reply Slower();
  Reply SetWarp(double warp);  // warp in [1, 100000]
  Reply RunToNextCommand();
  // `rewind TIME|MARK` (console_rewind.cpp): the parent's folder is finished and a branch
  // starts; std::invalid_argument (nothing changed) for a bad point or no journal.
  void Rewind(const std::string& at);

  bool running() const { return clock_.mode != RunMode::kPaused; }
  const ClockState& clock() const { return clock_; }
  control::Session& session() { return *session_; }
  const control::Session& session() const { return *session_; }
  scripting::ProcedureEngine* engine() { return engine_.get(); }
  const scripting::ProcedureEngine* engine() const { return engine_.get(); }
  bool procedure_active() const { return engine_ != nullptr && engine_->any_active(); }
  // Issue 11: the run folder and options of the session now flown (a rewind changes them).
  const ConsoleOptions& options() const { return options_; }
  // A new number for every session started (a rewind): terminals reset their view on it.
  int generation() const { return generation_; }
  // Started as a branch: the parent's operator lines replayed (the : line's history).
  const std::vector<std::string>& replayed_lines() const { return replayed_lines_; }
  const Notice& notice() const { return notice_; }
  // Frames advanced so far (a terminal redraws when it changes).
  long frames() const { return frames_; }
  // What every terminal's view model shares (issue 29: many stations, one session).
  ViewCache& view_cache() const { return view_cache_; }

 private:
  void StartSession();
  void Notify(const std::string& text, bool error, const std::string& instructor_text = {});
  void AdvanceFrame(Clock::time_point now);
  // Issue 11 (console_rewind.cpp): the replay of a branch's parent inputs, frame-free.
  static void ReplayEngineOptions(const scripting::BranchPoint& branch, scripting::EngineOptions& eo);
  void ReplayBranch(const scripting::BranchPoint& branch);
  void AdvanceSessionTo(double t);

  ConsoleOptions options_;
  std::unique_ptr<control::Session> session_;
  std::unique_ptr<scripting::ProcedureEngine> engine_;
  ClockState clock_;
  Pacer pacer_;
  Notice notice_;
  int generation_ = 0;
  long frames_ = 0;
  mutable ViewCache view_cache_;  // a cache: filling it changes nothing a caller sees
  std::vector<std::string> replayed_lines_;
  bool finished_ = false;
  int finished_code_ = 0;
  bool interrupted_ = false;
  Clock::time_point last_advance_{}, next_frame_{};
  Clock::time_point session_wall0_{};  // when this session (or branch) started
};

}  // namespace tiltops::console
