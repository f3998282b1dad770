// Lua 5.4 operation procedures (the engine). One sandboxed Lua state per session; each
// procedure is a coroutine resumed by the session clock (OpenResty's ngx.sleep pattern):
// wait(s) / wait_until(t) / wait_for(pred, timeout) record a wake-up and yield. The same
// executor runs in the console and headless, so a procedure gives the same numbers in both.
// A procedure error never takes the session down: it is reported with file:line and a
// traceback, the procedure stops in a known state, the simulation runs on.
#pragma once

#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/operator_language.hpp"
#include "control/session.hpp"

namespace tiltops::scripting {

struct EngineOptions {
  bool instructor = false;      // truth() readable (instructor view, tests); never for operators
  std::string out_dir;          // the only folder a procedure may write to (empty: none)
  // Answers to ask/confirm prompts, by prompt key, for headless runs (never block there).
  std::vector<std::pair<std::string, std::string>> answers;
  bool interactive = false;     // console: prompts wait for AnswerPrompt (the clock runs on)
  int instruction_limit = 50'000'000;  // per resume, then "endless loop?" error
  // Added by scripting/ (add-only):
  // When the run ends (headless: its duration), for run_end(); infinity: open-ended (console).
  double run_end_s = std::numeric_limits<double>::infinity();
  bool halt_when_done = false;  // Session::RequestHalt when the procedure ends (tests)
  std::string lib_dir;          // require() root; empty: <ProceduresDir()>/lib
  std::size_t memory_limit_bytes = std::size_t{256} << 20;  // of the session's Lua state
  std::size_t output_limit_bytes = std::size_t{64} << 20;  // output.* files, per procedure
  double wall_limit_s = 10.0;   // per resume or callback (a runaway pattern, a memory-bomb loop)
  // The operator file's `answer KEY ...` lines, (time tag, KEY), for a headless replay of a
  // console session: a prompt whose KEY has such a line still to come waits for it, as in
  // the console (the clock runs on; the timeout and the default as there), instead of
  // taking the --answer or the default at once. Each executed line uses up one.
  std::vector<std::pair<double, std::string>> scheduled_answers;
  // Issue 29: false for a live procedure's engine, which the session's host (the engine
  // that started it) drives: it does not register itself with the session.
  bool session_host = true;
};

enum class ProcedureState { kNone, kRunning, kWaiting, kPaused, kPrompting, kFinished, kFailed, kAborted };
std::string_view ToString(ProcedureState state);

struct StepStatus {
  enum class State { kPending, kRunning, kPassed, kFailed };
  std::string name;
  State state = State::kPending;
  double t_start_s = 0.0, t_end_s = 0.0;
  std::string message;
  int checks_failed = 0;       // checks that failed while it ran: a step with one is failed (✗)
};

struct Prompt {
  bool active = false;
  std::string kind;            // "ask" or "confirm"
  std::string key;             // answer key (for --answer KEY=VALUE and operator files)
  std::string text;
  std::string default_answer;
  std::vector<std::string> choices;  // ask's allowed answers (empty: any; confirm: none)
};

// What a console shows of the running procedure (a read-only snapshot).
struct ProcedureView {
  std::string name, path;
  ProcedureState state = ProcedureState::kNone;
  std::string state_text;      // e.g. "waiting until t=5400.0 s", "wait_for(yaw settled) 12 min left"
  int current_line = 0;        // line in `path` where it is (yielded or running)
  std::string current_step;
  std::vector<StepStatus> steps;
  std::vector<std::string> source_lines;
  Prompt prompt;
  std::string error;           // "file:line: message" when failed
  double wake_time_s = 0.0;
  // Issue 29: the state as the operator reads it: "finished, 2 check(s) failed" when it
  // finished with failed checks (ProcedureOutcome), otherwise ToString(state).
  std::string outcome;
  int checks_passed = 0, checks_failed = 0;
};

// "finished, N check(s) failed" for a finished procedure with failed checks, else the state.
std::string ProcedureOutcome(ProcedureState state, int checks_failed);

class ProcedureEngine final : public control::ProcedureHost, public control::ProcedureControl {
 public:
  // (Added note: the engine registers itself as the session's ProcedureHost and
  // unregisters in its destructor; destroy it before the session.)
  ProcedureEngine(control::Session& session, EngineOptions options);
  ~ProcedureEngine() override;
  ProcedureEngine(const ProcedureEngine&) = delete;
  ProcedureEngine& operator=(const ProcedureEngine&) = delete;

  // Loads the procedure and runs it from the session's current time until it first
  // yields. Throws std::invalid_argument for a missing file or a syntax error (file:line).
  // (Added note: before the session's first telemetry frame it starts right after that
  // frame, at the same instant, so that tlm() has something to read.)
  void Start(const std::string& path);
  ProcedureState state() const;
  bool active() const;  // started and not finished, failed or aborted
  ProcedureView View() const;
  // Answers the open prompt, whatever its key (empty: the default). Throws
  // std::invalid_argument when none is open or the answer is not allowed.
  void AnswerPrompt(const std::string& answer);
  // {"procedure": {...}}: the member summary.json gets (name, state, steps, error), or
  // {"procedure": null} before any Start.
  nlohmann::ordered_json Summary() const;

  // control::ProcedureHost
  double NextWakeTime() const override;
  void Wake(double t) override;
  void OnFrame(const control::FrameRecord& frame) override;
  // control::ProcedureControl
  // verb on the focused procedure: the live one started last that is still active, else
  // the one started by Start (scripting/live_procedures.cpp).
  std::string ControlProcedure(const std::string& verb) override;
  bool procedure_paused() const override;
  // Whether prompts opened from now on wait for the operator (EngineOptions::interactive): a
  // rewind replays a headless parent's prompts as it ran them, then hands over (issue 11).
  void set_interactive(bool interactive);
  // The operator language's `answer KEY VALUE`: the open prompt must have that key. Uses
  // up the next scheduled answer of KEY (EngineOptions::scheduled_answers) either way.
  std::string AnswerPrompt(const std::string& key, const std::string& value) override;

  // Added by scripting/ (add-only):
  // The procedure stopped on a Lua error (runtime error, endless loop, forbidden call), as
  // opposed to a failed require_that/precondition (a check) or an abort.
  bool errored() const;
  std::string error() const;       // "file:line: message", empty when none
  std::string traceback() const;   // of the error, when there is one
  std::string name() const;        // the running (or last) procedure's name, "" before Start

  // Issue 29 (scripting/live_procedures.cpp): live procedures, started beside the one of
  // Start (the daily plan) by the operator's `proc run NAME [KEY=VALUE...]`, each in its
  // own engine (its own Lua state, budget and record) driven by this one's clock. NAME is
  // procedures/NAME.lua or a path; KEY=VALUE are its param() values (after --answer's).
  std::string RunProcedure(const std::string& name, const std::vector<std::string>& args) override;
  std::string ListProcedures() override;  // one line per procedure: name, outcome, step
  // verb ("pause", "resume", "step", "abort") on the procedure called `name`.
  std::string ControlNamedProcedure(const std::string& verb, const std::string& name) override;
  // Every procedure started, Start's first, then the live ones in the order they started.
  std::vector<ProcedureView> Views() const;
  // Whether any of them has a prompt open (what Views would say, without copying them).
  bool prompt_open() const;
  // The view of the procedure a verb without a name is for (see ControlProcedure).
  ProcedureView FocusedView() const;
  bool any_active() const;   // Start's or a live one
  bool any_started() const;  // Start was called, or a live procedure started
  // What the operator language gets for `line`: this engine once a procedure has started or
  // when the line starts one, else null ("no procedure is running", as without an engine), so
  // that the console (always a host) and a headless replay treat every line alike.
  control::ProcedureControl* ControlFor(const std::string& line);
  // The first live procedure that stopped on a Lua error: "NAME: file:line: message"; empty: none.
  std::string live_error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<ProcedureEngine>> live_;  // issue 29, in the order started
  // The engine a verb without a name is for (see ControlProcedure).
  ProcedureEngine& Focused();
  // The engine whose procedure is called `name` (the last one started of that name), or null.
  ProcedureEngine* Named(const std::string& name);
  std::string ControlOwn(const std::string& verb);  // verb on this engine's own procedure
  void WakeOwn(double t);
  void OnFrameOwn(const control::FrameRecord& frame);
};

// `tiltops check`: syntax, and every command name and argument that can be checked
// without running. Returns the problems as "file:line: message" (empty: all good).
std::vector<std::string> CheckProcedureFile(const std::string& path);

// `tiltops test`: runs procedure tests (files or folders of *.lua; default
// procedures/tests), one line per test and a closing "N passed, N failed". Optional JUnit
// XML report. Returns the exit code (0 all passed, 1 a test failed, 2 bad input).
int RunProcedureTests(const std::vector<std::string>& paths, const std::string& junit_path, std::ostream& out);

}  // namespace tiltops::scripting
