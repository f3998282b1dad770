// Internal to scripting/: the procedure engine's state (EngineState), shared by
// the executor (procedure_engine.cpp: coroutines, clock, pause/step/abort, the record) and
// the Lua bindings (procedure_api.cpp: the lua_CFunctions of the procedure API).
//
// One Lua state per engine (per session). Every procedure runs in its own coroutine with its
// own _ENV whose __index is the API table; the API table and every table it holds are
// read-only to procedures, and reading an undefined global is an error.
#pragma once

#include <lua.hpp>

#include <array>
#include <cstddef>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include "control/command.hpp"
#include "scripting/lua_util.hpp"
#include "scripting/sandbox.hpp"
#include "scripting/procedure_engine.hpp"

namespace tiltops::scripting {

inline constexpr double kNeverWake = std::numeric_limits<double>::infinity();

// What a suspended procedure waits for.
enum class WaitKind {
  kNone,
  kTime,       // wait(), wait_until(): wake_t
  kPredicate,  // wait_for(): a Lua predicate evaluated every telemetry frame; wake_t = timeout
  kCommand,    // handle:wait(): a command reaching a closed state; wake_t = timeout
  kPrompt,     // ask()/confirm() in the console: an answer; wake_t = timeout (or never)
  kStepPause,  // single-stepping stopped at the start of a step()
};

// Why a procedure stopped before its end.
enum class StopKind { kNone, kError, kCheck, kAborted };

struct Watchdog {
  int id = 0;
  int fn_ref = LUA_NOREF;
  double period_s = 0.0;
  double next_t = 0.0;
  std::string name;
};

// ProcedureEngine::Impl is this (procedure_engine.cpp); the bindings see it as EngineState.
// The limits of one resume (or one callback: instructions, wall time, memory) are shared by
// every coroutine the procedure creates (sandbox.hpp's RunLimits).
inline constexpr size_t kMaxWatchdogs = 64;
inline constexpr size_t kMaxLogLine = 4096;

// What one run of a procedure may create (CountCreated): past a limit the call that would
// create one more is an error naming the limit, so that a loop cannot fill the session's
// memory, the queue or the run folder. The totals grow with the simulated time since the run
// started (a base plus an allowance per simulated day): a ten-year daily plan creates far
// more than a loop should in its first instant, and far less per day than a loop would.
enum class Created {
  kCommand,      // cmd.*, schedule.at: kMaxPendingCommands open at once, kCommandsPerRun in all
  kEvent,        // log, print, check, require_that, step, ask/confirm, watchdog: kEventsPerRun
  kOutputFile,   // output.write/append of a new name: kOutputFilesPerRun
  kStep,         // a step of a new name (a record of the summary): kStepsPerRun
};
struct CreationLimit {
  double base, per_day;
  // The limit at simulated time t_s (seconds since the run started).
  double At(double t_s) const { return base + per_day * (t_s > 0.0 ? t_s : 0.0) / 86400.0; }
};
inline constexpr int kMaxPendingCommands = 1'000;
inline constexpr CreationLimit kCommandsPerRun{100'000, 20'000};  // the daily plan: ~50 a day
inline constexpr CreationLimit kEventsPerRun{200'000, 50'000};    // the daily plan: ~300 a day
inline constexpr CreationLimit kStepsPerRun{1'000, 100};          // the daily plan: ~3 a day
inline constexpr CreationLimit kOutputFilesPerRun{256, 10};       // the daily plan: 1 a day

// What one run of a procedure (Start to its end) changes; Start resets it by assignment
// (EngineState::ResetRun), so that no field can be missed.
struct RunState {
  bool started = false;
  std::string name, path;
  std::vector<std::string> source_lines;
  ProcedureState state = ProcedureState::kNone;
  lua_State* co = nullptr;       // its coroutine, anchored by co_ref
  int co_ref = LUA_NOREF;
  int env_ref = LUA_NOREF;

  // --- what it waits for ---
  WaitKind wait = WaitKind::kNone;
  double wake_t = kNeverWake;    // kTime: the wake-up; otherwise the timeout (never: none)
  bool ready = false;            // the awaited thing happened at ready_t: resume then
  double ready_t = 0.0;
  bool wait_held = false;        // what wait_for / handle:wait report
  int pred_ref = LUA_NOREF;      // kPredicate: the predicate
  int wait_command = 0;          // kCommand: the command id
  std::string wait_text;         // what the console shows ("yaw settled")
  Prompt prompt;                 // kPrompt
  std::vector<std::string> prompt_choices;  // ask's allowed answers (empty: any)
  std::string prompt_answer;
  double next_wake = kNeverWake; // cached NextWakeTime(): the session asks often

  // --- operator control ---
  bool paused = false;
  bool single_step = false;      // run to the next step()/yield, then pause
  double last_resume_t = -1.0;   // to stop a procedure that never lets time pass
  int resumes_at_same_t = 0;

  // --- the record ---
  std::vector<StepStatus> steps;
  std::vector<int> open_steps;   // indices into steps, innermost last
  std::string current_step;
  int current_line = 0;
  std::vector<Watchdog> watchdogs;
  int next_watchdog_id = 1;
  bool in_callback = false;      // running a watchdog or a wait_for predicate (main thread)
  std::string fatal;             // sticky: once set the procedure stops, pcall cannot keep it
  StopKind stop_kind = StopKind::kNone;
  std::string error, traceback;
  std::string step_error, step_traceback;  // the last error caught by step() (prelude)
  int commands_sent = 0, checks_passed = 0, checks_failed = 0;
  int commands_submitted = 0;    // accepted or not: each makes a command record
  int events_created = 0;        // Created::kEvent
  double budget_t = std::numeric_limits<double>::quiet_NaN();  // the instant `limits` is for
  std::vector<std::string> prompts_log;    // "key: answer (source)" for the summary
  std::size_t output_bytes = 0;            // written to the run folder by output.*
  std::vector<std::pair<std::string, std::size_t>> output_files;  // name -> size written
  std::vector<control::Axis> claims;       // axes it holds (axis.claim): given back by Stop
};

// The engine: what lives as long as the session's Lua state, plus the current run.
struct EngineState : RunState {
  EngineState(control::Session& s, EngineOptions o)
      : session(s), options(std::move(o)), scheduled_answer_done(options.scheduled_answers.size(), false) {}

  control::Session& session;
  EngineOptions options;
  RunLimits limits;                // of the current resume or callback
  // Arms the count hook on thread (before a resume or a callback). Everything Lua runs at
  // one simulated instant (resumes after wait(0), watchdogs, wait_for conditions) shares one
  // budget: the limits reset only when time has passed.
  void ArmInstructionBudget(lua_State* thread);
  // One more thing of `kind` (Created): throws std::length_error naming the limit when the
  // run already has as many as it may. Call inside a binding's try.
  void CountCreated(Created kind);
  LuaStatePtr L;                 // the session's Lua state
  int api_ref = LUA_NOREF;       // registry: the API table (the __index of every _ENV)
  int loaded_ref = LUA_NOREF;    // registry: require() cache
  int channels_ref = LUA_NOREF;  // registry: channel name -> index (fast tlm lookups)
  // options.scheduled_answers[i] has been executed (its operator line ran); for the session
  // (not reset by a new Start).
  std::vector<bool> scheduled_answer_done;

  // Releases the run's Lua references and starts a fresh RunState.
  void ResetRun() {
    Release();
    static_cast<RunState&>(*this) = RunState{};
  }

  // --- helpers shared by the executor and the bindings ---
  bool active() const {
    return state == ProcedureState::kRunning || state == ProcedureState::kWaiting ||
           state == ProcedureState::kPaused || state == ProcedureState::kPrompting;
  }
  void Log(const std::string& text);
  void LogError(const std::string& text);
  void UpdateNextWake();
  // The procedure's coroutine is about to yield for `kind`: records it (the binding then
  // lua_yields). wake = wake-up time or timeout; one later than now but less than a
  // telemetry period away becomes a period away (time is quantized to the frame: a loop of
  // wait(1e-9) cannot make the session step a million times per frame).
  void BeginWait(WaitKind kind, double wake, std::string text);
  // Marks the awaited thing as happened now (resumed at the session's next Wake).
  void MarkReady(double t);
  // An operator-file `answer` line for key is still to come (at or after now): a prompt of
  // that key waits for it (headless replay), as the console waits for the operator.
  bool AnswerScheduled(const std::string& key) const;
  void Release();  // unanchors the coroutine, the predicate and the watchdogs
  void Stop(ProcedureState final_state, StopKind kind, const std::string& message, const std::string& tb);
  std::string Location(lua_State* co_or_L) const;  // "file:line" of the innermost procedure frame
};

// ProcedureEngine's state (procedure_engine.cpp, live_procedures.cpp).
struct ProcedureEngine::Impl : EngineState {
  using EngineState::EngineState;
};

// The engine of a lua_State (stored in its extra space; coroutines inherit it).
EngineState* EngineOf(lua_State* L);
void SetEngineOf(lua_State* L, EngineState* impl);

// Builds the API table (registry api_ref), the require cache, runs the Lua prelude (step,
// precondition, wait_check, pcall wrappers). A lua_CFunction: call it in protected mode
// with the Impl as light userdata.
int OpenProcedureApi(lua_State* L);
// Creates a procedure's _ENV (strict globals over the API table). stack: [] -> [env]
void PushProcedureEnv(lua_State* L);

// --- what `tiltops check` knows about the API (the bindings use the same tables) ---
struct ArgSpec {
  const char* name;
  int lua_type;      // LUA_TNUMBER, LUA_TBOOLEAN, LUA_TSTRING; -1: number or time-tag string
  bool required;
};
struct CommandSpec {
  const char* name;  // "pivot_pair": cmd.pivot_pair{...} and schedule.at(t, "pivot_pair", {...})
  control::CommandKind kind;
  std::array<ArgSpec, 6> args;  // terminated by name == nullptr
};
const std::vector<CommandSpec>& CommandSpecs();
const CommandSpec* FindCommandSpec(std::string_view name);
// "deg, at, why"
std::string ArgNames(const CommandSpec& spec);
// Members of the API tables: {"cmd", {"pivot_pair", ...}}, {"tlm", {...}}, ...
struct ApiTable {
  const char* name;
  std::vector<std::string> members;
};
const std::vector<ApiTable>& ApiTables();
const std::vector<std::string>& ApiGlobals();         // every top-level name
const std::vector<std::string>& ForbiddenGlobals();   // os, io, package, debug, ...
std::string ForbiddenHint(std::string_view name);     // why it is not there and what to use

}  // namespace tiltops::scripting
