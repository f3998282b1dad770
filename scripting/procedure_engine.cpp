// The procedure executor: one Lua state per session, the procedure a coroutine resumed by
// the session's clock (OpenResty's ngx.sleep pattern). Lifecycle:
//
//   Start(path) ─ load (syntax error: throws) ─ resume ─┬─ yields in wait/wait_for/ask/... → kWaiting
//                                                      ├─ returns                         → kFinished
//                                                      └─ raises                          → kFailed
//   Session clock: OnFrame (watchdogs, wait_for predicates) → Wake(t) when NextWakeTime() ≤ t → resume
//   Operator: pause (wake-ups deferred) · resume · step (to the next step()/yield) · abort
//
// Every Lua call made from here (not from inside a lua_CFunction) is a protected call: the
// engine runs between session steps, where an unprotected Lua error would abort the process.
#include "scripting/procedure_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "persistence/recorder.hpp"
#include "scripting/procedure_api.hpp"
#include "scripting/procedure_summary.hpp"
#include "util/input_file.hpp"
#include "util/echo_value.hpp"

namespace tiltops::scripting {
namespace {

// A procedure that yields without time passing this often at one instant is stuck.
constexpr int kMaxResumesPerInstant = 10'000;

std::string FmtDuration(double s) {
  if (s < 0) s = 0;
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60.0);
  if (s < 2 * 86400.0) return fmt::format("{:.1f} h", s / 3600.0);
  return fmt::format("{:.1f} d", s / 86400.0);
}

// Runs fn(L, ctx) in protected mode; returns the error message ("" when it succeeded).
struct ProtectedTask {
  void (*fn)(lua_State*, void*);
  void* ctx;
};

int ProtectedTrampoline(lua_State* L) {
  auto* task = static_cast<ProtectedTask*>(lua_touserdata(L, 1));
  lua_remove(L, 1);  // stack: []
  task->fn(L, task->ctx);
  return 0;
}

std::string RunProtected(lua_State* L, void (*fn)(lua_State*, void*), void* ctx) {
  ProtectedTask task{fn, ctx};
  const int top = lua_gettop(L);
  lua_pushcfunction(L, ProtectedTrampoline);
  lua_pushlightuserdata(L, &task);  // stack: [..., trampoline, task]
  const int status = ProtectedCall(L, 1, 0);
  std::string error = status == LUA_OK ? std::string() : ToMessage(L, -1);
  lua_settop(L, top);
  return error;
}

// A message as long as a log line at most (a 32 MiB error message is cut like log lines).
std::string CutLine(const std::string& text) {
  return text.size() <= kMaxLogLine ? text : text.substr(0, kMaxLogLine) + "… (cut)";
}

// "file:line: message\nstack traceback: ..." -> the first line and the rest.
std::pair<std::string, std::string> SplitTraceback(const std::string& text) {
  const size_t p = text.find("\nstack traceback:");
  if (p == std::string::npos) return {text, {}};
  return {text.substr(0, p), text};
}

}  // namespace

std::string ProcedureOutcome(ProcedureState state, int checks_failed) {
  if (state == ProcedureState::kFinished && checks_failed > 0) return fmt::format("finished, {} check(s) failed", checks_failed);
  return std::string(ToString(state));
}

std::string_view ToString(ProcedureState state) {
  switch (state) {
    case ProcedureState::kNone: return "none";
    case ProcedureState::kRunning: return "running";
    case ProcedureState::kWaiting: return "waiting";
    case ProcedureState::kPaused: return "paused";
    case ProcedureState::kPrompting: return "prompting";
    case ProcedureState::kFinished: return "finished";
    case ProcedureState::kFailed: return "failed";
    case ProcedureState::kAborted: return "aborted";
  }
  return "?";
}

// --------------------------------------------------------------------------- Impl helpers

void EngineState::Log(const std::string& text) {
  const std::string line = text.size() <= kMaxLogLine ? text : text.substr(0, kMaxLogLine) + "… (cut)";
  session.Log(control::EventKind::kProcedure, name.empty() ? "procedure" : name, line);
}

void EngineState::LogError(const std::string& text) {
  session.Log(control::EventKind::kError, name.empty() ? "procedure" : name, text);
}

void EngineState::UpdateNextWake() {
  if (!active() || paused || co == nullptr || wait == WaitKind::kNone) {
    next_wake = kNeverWake;
  } else if (ready) {
    next_wake = ready_t;
  } else {
    next_wake = wake_t;
  }
}

void EngineState::BeginWait(WaitKind kind, double wake, std::string text) {
  const double now = session.time();
  const double frame = session.scenario().sensors.telemetry_period_s;
  if (wake > now && frame > 0.0 && wake < now + frame) wake = now + frame;
  wait = kind;
  wake_t = wake;
  ready = false;
  wait_held = false;
  wait_text = std::move(text);
  if (kind == WaitKind::kStepPause) {
    ready = true;  // nothing to wait for: resumes as soon as it is not paused
    ready_t = wake;
  }
}

void EngineState::MarkReady(double t) {
  ready = true;
  ready_t = t;
  UpdateNextWake();
}

bool EngineState::AnswerScheduled(const std::string& key) const {
  const double now = session.time();
  for (size_t i = 0; i < options.scheduled_answers.size(); ++i) {
    const auto& [t_s, k] = options.scheduled_answers[i];
    if (!scheduled_answer_done[i] && k == key && t_s >= now) return true;
  }
  return false;
}

void EngineState::Release() {
  lua_State* Ls = L.get();
  for (int* ref : {&co_ref, &pred_ref, &env_ref}) {
    if (*ref != LUA_NOREF) luaL_unref(Ls, LUA_REGISTRYINDEX, *ref);
    *ref = LUA_NOREF;
  }
  for (Watchdog& w : watchdogs) {
    if (w.fn_ref != LUA_NOREF) luaL_unref(Ls, LUA_REGISTRYINDEX, w.fn_ref);
  }
  watchdogs.clear();
  co = nullptr;  // collected with its stack once unanchored
}

void EngineState::Stop(ProcedureState final_state, StopKind kind, const std::string& message,
                                 const std::string& tb) {
  const double t = session.time();
  for (int i : open_steps) {
    StepStatus& s = steps[static_cast<size_t>(i)];
    s.state = StepStatus::State::kFailed;
    s.t_end_s = t;
    s.message = message.empty() ? std::string(ToString(final_state)) : message;
  }
  open_steps.clear();
  current_step.clear();
  state = final_state;
  // Issue 29: the axes it held go back whatever the end (finished, failed, aborted).
  for (control::Axis a : claims) session.ReleaseAxisClaim(a, name, name + " " + std::string(ToString(final_state)));
  claims.clear();
  stop_kind = kind;
  error = CutLine(message);
  // The traceback repeats the message on its first line: keep that line as short.
  traceback = tb.size() > message.size() && tb.compare(0, message.size(), message) == 0
                  ? error + tb.substr(message.size())
                  : tb;
  prompt.active = false;
  paused = single_step = false;
  wait = WaitKind::kNone;
  ready = false;
  Release();
  next_wake = kNeverWake;
  switch (final_state) {
    case ProcedureState::kFinished:
      if (checks_failed > 0) {
        LogError(fmt::format("procedure {}: {} check(s) passed, {} command(s)", ProcedureOutcome(final_state, checks_failed),
                             checks_passed, commands_sent));
      } else {
        Log(fmt::format("procedure finished: {} check(s) passed, {} failed, {} command(s)", checks_passed, checks_failed,
                        commands_sent));
      }
      break;
    case ProcedureState::kAborted: LogError("procedure aborted: " + error); break;
    default: LogError("procedure failed: " + error); break;
  }
  if (options.halt_when_done) session.RequestHalt("procedure " + name + " " + std::string(ToString(final_state)));
}

std::string EngineState::Location(lua_State* thread) const {
  if (thread == nullptr) return path;
  const std::string chunk = "@" + path;
  lua_Debug ar;
  for (int level = 0; lua_getstack(thread, level, &ar) != 0; ++level) {
    if (lua_getinfo(thread, "Sl", &ar) != 0 && ar.currentline > 0 && chunk == ar.source) {
      return path + ":" + std::to_string(ar.currentline);
    }
  }
  return path;
}

// --------------------------------------------------------------------------- executor

namespace {

void UpdateLine(EngineState& e) {
  if (e.co == nullptr) return;
  const std::string chunk = "@" + e.path;
  lua_Debug ar;
  for (int level = 0; lua_getstack(e.co, level, &ar) != 0; ++level) {
    if (lua_getinfo(e.co, "Sl", &ar) != 0 && ar.currentline > 0 && chunk == ar.source) {
      e.current_line = ar.currentline;
      return;
    }
  }
}

struct TracebackCtx {
  lua_State* co;
  const char* msg;
  std::string* out;
};

std::string TracebackOf(lua_State* L, lua_State* co, const std::string& msg) {
  std::string out;
  TracebackCtx ctx{co, msg.c_str(), &out};
  const std::string err = RunProtected(
      L,
      [](lua_State* Ls, void* p) {
        auto* c = static_cast<TracebackCtx*>(p);
        luaL_traceback(Ls, c->co, c->msg, 0);  // stack: [tb]
        size_t len = 0;
        const char* s = lua_tolstring(Ls, -1, &len);
        c->out->assign(s, len);  // no Lua call can raise after this in the task
      },
      &ctx);
  return err.empty() ? out : msg;
}

// The text of the error object on top of thread's stack (left there): a string or number
// as it is; __tostring honoured (run protected, under the limits); a table without it
// listed by its fields (never an address, so runs stay byte-identical).
std::string ErrorObjectText(EngineState& e, lua_State* thread) {
  const int type = lua_type(thread, -1);
  if (type == LUA_TSTRING) return ToMessage(thread, -1);
  lua_State* L = e.L.get();
  struct Ctx {
    EngineState* e;
    lua_State* thread;
    std::string* out;
  };
  std::string out;
  Ctx ctx{&e, thread, &out};
  const std::string err = RunProtected(
      L,
      [](lua_State* Ls, void* p) {
        auto* c = static_cast<Ctx*>(p);
        lua_pushvalue(c->thread, -1);
        lua_xmove(c->thread, Ls, 1);  // stack: [err]
        if (lua_type(Ls, 1) == LUA_TNUMBER || luaL_getmetafield(Ls, 1, "__tostring") != LUA_TNIL) {
          lua_settop(Ls, 1);
          c->e->ArmInstructionBudget(Ls);
          luaL_tolstring(Ls, 1, nullptr);  // stack: [err, text]
          DisarmLimits(Ls);
        } else {
          char text[kMaxErrorText];
          DescribeErrorObject(Ls, 1, text, sizeof text);
          lua_pushstring(Ls, text);        // stack: [err, text]
        }
        std::size_t len = 0;
        const char* s = lua_tolstring(Ls, -1, &len);
        c->out->assign(s, len);  // no Lua call can raise after this in the task
      },
      &ctx);
  DisarmLimits(L);
  PauseLimits(&e.limits);
  if (!err.empty()) return "(error object's __tostring failed: " + SplitTraceback(err).first + ")";
  return out;
}

// Resumes the procedure's coroutine and handles how it came back.
void Resume(EngineState& e) {
  lua_State* L = e.L.get();
  const double t = e.session.time();
  if (t == e.last_resume_t) {
    if (++e.resumes_at_same_t > kMaxResumesPerInstant) {
      e.Stop(ProcedureState::kFailed, StopKind::kError,
             fmt::format("{}: resumed {} times at t={:.3f} s without letting time pass (a wait(0) loop?)",
                 e.Location(e.co).c_str(), kMaxResumesPerInstant, t),
             {});
      return;
    }
  } else {
    e.last_resume_t = t;
    e.resumes_at_same_t = 0;
  }
  if (e.pred_ref != LUA_NOREF) {
    luaL_unref(L, LUA_REGISTRYINDEX, e.pred_ref);
    e.pred_ref = LUA_NOREF;
  }
  e.wait = WaitKind::kNone;
  e.ready = false;
  e.wake_t = kNeverWake;
  e.prompt.active = false;
  e.state = ProcedureState::kRunning;
  e.next_wake = kNeverWake;

  lua_State* co = e.co;
  e.ArmInstructionBudget(co);  // one budget per resume, shared by nested coroutines
  int nres = 0;
  const int status = lua_resume(co, L, 0, &nres);
  PauseLimits(&e.limits);
  if (status == LUA_YIELD) {
    lua_sethook(co, nullptr, 0, 0);
    lua_pop(co, nres);
    if (e.wait == WaitKind::kNone) {
      e.Stop(ProcedureState::kFailed, StopKind::kError,
             e.Location(co) + ": coroutine.yield() in the procedure body: use wait(), wait_until() or wait_for()", {});
      return;
    }
    e.state = e.wait == WaitKind::kPrompt ? ProcedureState::kPrompting : ProcedureState::kWaiting;
    UpdateLine(e);
    if (e.single_step) {
      e.single_step = false;
      e.paused = true;
      e.state = ProcedureState::kPaused;
      e.Log(fmt::format("paused after one step, at line {}", e.current_line));
    }
    e.UpdateNextWake();
    return;
  }
  if (status == LUA_OK) {
    e.Stop(ProcedureState::kFinished, StopKind::kNone, {}, {});
    return;
  }
  // An error: the coroutine is dead but its stack is intact for the traceback.
  std::string msg = CutLine(ErrorObjectText(e, co));
  std::string tb = (!e.step_traceback.empty() && msg == e.step_error) ? e.step_traceback : TracebackOf(L, co, msg);
  const StopKind kind = e.stop_kind != StopKind::kNone ? e.stop_kind : StopKind::kError;
  if (!e.fatal.empty()) msg = e.fatal;
  e.Stop(kind == StopKind::kAborted ? ProcedureState::kAborted : ProcedureState::kFailed, kind, msg, tb);
}

// Calls the function anchored at ref on the main thread (a watchdog, a wait_for predicate),
// with the instruction limit. Returns false and stops the procedure if it failed.
bool CallCallback(EngineState& e, int ref, bool* result) {
  lua_State* L = e.L.get();
  e.in_callback = true;
  e.ArmInstructionBudget(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);            // stack: [fn]
  const int status = ProtectedCall(L, 0, 1);         // stack: [result] or [msg + traceback]
  lua_sethook(L, nullptr, 0, 0);
  PauseLimits(&e.limits);
  e.in_callback = false;
  if (status == LUA_OK) {
    if (result != nullptr) *result = lua_toboolean(L, -1) != 0;
    lua_pop(L, 1);
    return true;
  }
  const std::string text = ToMessage(L, -1);
  lua_pop(L, 1);
  auto [msg, tb] = SplitTraceback(text);
  const StopKind kind = e.stop_kind != StopKind::kNone ? e.stop_kind : StopKind::kError;
  if (!e.fatal.empty()) msg = e.fatal;
  e.Stop(kind == StopKind::kAborted ? ProcedureState::kAborted : ProcedureState::kFailed, kind, msg, tb);
  return false;
}

void RunWatchdogs(EngineState& e, double t) {
  bool stopped_some = false;
  // A watchdog may arm or stop others; one armed now first runs at the next frame.
  const size_t n = e.watchdogs.size();
  for (size_t i = 0; i < n && i < e.watchdogs.size(); ++i) {
    Watchdog& w = e.watchdogs[i];
    if (w.fn_ref == LUA_NOREF) {
      stopped_some = true;
      continue;
    }
    if (t + 1e-9 < w.next_t) continue;
    w.next_t = t + w.period_s;
    const int ref = w.fn_ref;
    if (!CallCallback(e, ref, nullptr)) return;  // the procedure stopped (watchdogs released)
    if (!e.active()) return;
  }
  if (stopped_some) std::erase_if(e.watchdogs, [](const Watchdog& w) { return w.fn_ref == LUA_NOREF; });
}

std::string WaitText(const EngineState& e) {
  const double now = e.session.time();
  const std::string left = std::isfinite(e.wake_t) ? ", " + FmtDuration(e.wake_t - now) + " left" : "";
  switch (e.wait) {
    case WaitKind::kTime: return fmt::format("waiting until t={:.1f} s (in {})", e.wake_t, FmtDuration(e.wake_t - now).c_str());
    case WaitKind::kPredicate: return "wait_for(" + e.wait_text + ")" + left;
    case WaitKind::kCommand: return "waiting for " + e.wait_text + left;
    case WaitKind::kPrompt: return e.prompt.kind + " " + e.prompt.key + ": " + e.prompt.text + left;
    case WaitKind::kStepPause: return "at step '" + e.wait_text + "'";
    case WaitKind::kNone: break;
  }
  return "running";
}

}  // namespace

// --------------------------------------------------------------------------- ProcedureEngine


ProcedureEngine::ProcedureEngine(control::Session& session, EngineOptions options)
    : impl_(std::make_unique<Impl>(session, std::move(options))) {
  Impl& e = *impl_;
  e.L = NewLuaState(e.options.memory_limit_bytes);
  lua_State* L = e.L.get();
  SetEngineOf(L, &e);
  OpenSandboxLibs(L);
  lua_pushcfunction(L, OpenProcedureApi);
  lua_pushlightuserdata(L, &e);
  if (ProtectedCall(L, 1, 0) != LUA_OK) {
    const std::string msg = ToMessage(L, -1);
    throw std::runtime_error("procedure engine: cannot build the procedure API: " + msg);
  }
  // The engine is the session's procedure host for as long as it lives (a live
  // procedure's engine is driven by the host that started it: issue 29).
  if (e.options.session_host) session.SetProcedureHost(this);
}

ProcedureEngine::~ProcedureEngine() {
  live_.clear();
  Impl& e = *impl_;
  if (e.options.session_host) e.session.SetProcedureHost(nullptr);
  for (control::Axis a : e.claims) e.session.ReleaseAxisClaim(a, e.name, "its engine closed");
  e.claims.clear();
  e.Release();
}

void ProcedureEngine::Start(const std::string& path) {
  Impl& e = *impl_;
  if (e.active()) {
    throw std::invalid_argument("procedure " + e.name + " is still " + std::string(ToString(e.state)) +
                                ": abort it before starting " + path);
  }
  const std::string source = util::ReadInputFile(path, util::input::kProcedure);  // issue 26: the one reader

  e.ResetRun();
  e.path = path;
  e.name = std::filesystem::path(path).stem().string();
  {
    std::istringstream lines(source);
    for (std::string line; std::getline(lines, line);) e.source_lines.push_back(line);
  }
  const std::string chunkname = "@" + path;

  struct Ctx {
    Impl* e;
    const std::string* source;
    const std::string* chunkname;
    int status;
  } ctx{&e, &source, &chunkname, LUA_OK};
  const std::string err = RunProtected(
      e.L.get(),
      [](lua_State* L, void* p) {
        auto* c = static_cast<Ctx*>(p);
        lua_State* co = lua_newthread(L);                      // stack: [co]
        c->e->co = co;
        c->e->co_ref = luaL_ref(L, LUA_REGISTRYINDEX);          // stack: []
        PushProcedureEnv(L);                                    // stack: [env]
        lua_pushvalue(L, -1);
        c->e->env_ref = luaL_ref(L, LUA_REGISTRYINDEX);         // stack: [env]
        c->status = LoadText(co, *c->source, *c->chunkname);    // co: [chunk] or [msg]
        if (c->status == LUA_OK) {
          lua_xmove(L, co, 1);                                  // co: [chunk, env]
          lua_setupvalue(co, -2, 1);                            // co: [chunk] with _ENV = env
        }
      },
      &ctx);
  if (!err.empty()) {
    e.Release();
    throw std::runtime_error("procedure " + path + ": " + err);
  }
  e.started = true;
  if (ctx.status != LUA_OK) {
    const std::string msg = ToMessage(e.co, -1);
    e.Stop(ProcedureState::kFailed, StopKind::kError, msg, {});
    throw std::invalid_argument(msg);
  }
  e.Log("procedure " + path + " started");
  if (e.session.latest() == nullptr) {
    // No telemetry yet: start at this same instant, right after the first frame (the
    // session processes the frame before it wakes procedures).
    e.state = ProcedureState::kWaiting;
    e.BeginWait(WaitKind::kTime, e.session.time(), "the first telemetry frame");
    e.UpdateNextWake();
    return;
  }
  e.state = ProcedureState::kRunning;
  Resume(e);
}

ProcedureState ProcedureEngine::state() const { return impl_->state; }
bool ProcedureEngine::active() const { return impl_->active(); }
void ProcedureEngine::set_interactive(bool interactive) {
  impl_->options.interactive = interactive;
  for (const auto& l : live_) l->set_interactive(interactive);  // issue 29: and the live ones
}
bool ProcedureEngine::errored() const { return impl_->stop_kind == StopKind::kError; }
std::string ProcedureEngine::error() const { return impl_->error; }
std::string ProcedureEngine::traceback() const { return impl_->traceback; }
std::string ProcedureEngine::name() const { return impl_->name; }

void ProcedureEngine::WakeOwn(double t) {
  Impl& e = *impl_;
  if (e.next_wake > t || !e.active() || e.paused) return;
  switch (e.wait) {
    case WaitKind::kPredicate:
    case WaitKind::kCommand: e.wait_held = e.ready; break;
    case WaitKind::kPrompt:
      if (!e.ready) {
        e.prompt_answer = e.prompt.default_answer;
        e.Log(e.prompt.kind + " " + e.prompt.key + ": no answer in time: took default " + e.prompt.default_answer);
        e.prompts_log.push_back(e.prompt.key + ": " + e.prompt.default_answer + " (timeout)");
      }
      break;
    case WaitKind::kTime:
    case WaitKind::kStepPause:
    case WaitKind::kNone: break;
  }
  Resume(e);
}

void ProcedureEngine::OnFrameOwn(const control::FrameRecord& frame) {
  Impl& e = *impl_;
  if (!e.active()) return;  // the hot path when nothing runs
  const double t = frame[control::kChT];
  if (!e.watchdogs.empty()) {
    RunWatchdogs(e, t);  // also while paused: they guard the spacecraft
    if (!e.active()) return;
  }
  if (e.paused || e.ready) return;
  if (e.wait == WaitKind::kPredicate) {
    bool held = false;
    if (!CallCallback(e, e.pred_ref, &held)) return;
    if (held) e.MarkReady(t);
  } else if (e.wait == WaitKind::kCommand) {
    const control::Command* c = e.session.queue().Find(e.wait_command);
    if (c == nullptr || !c->is_open()) e.MarkReady(t);
  }
}

std::string ProcedureEngine::ControlOwn(const std::string& verb) {
  Impl& e = *impl_;
  if (!e.active()) {
    throw std::invalid_argument(e.started ? "procedure " + e.name + " is not running (" +
                                                std::string(ToString(e.state)) + ")"
                                          : "no procedure is running");
  }
  if (verb == "pause") {
    if (e.paused) throw std::invalid_argument("procedure " + e.name + " is already paused");
    e.paused = true;
    e.single_step = false;
    e.state = ProcedureState::kPaused;
    e.UpdateNextWake();
    e.Log(fmt::format("paused by the operator at line {} ({})", e.current_line, WaitText(e).c_str()));
    return "procedure " + e.name + " paused";
  }
  if (verb == "resume") {
    if (!e.paused && !e.single_step) throw std::invalid_argument("procedure " + e.name + " is not paused");
    e.paused = false;
    e.single_step = false;
    e.state = e.wait == WaitKind::kPrompt ? ProcedureState::kPrompting : ProcedureState::kWaiting;
    e.UpdateNextWake();
    e.Log("resumed by the operator");
    return "procedure " + e.name + " resumed";
  }
  if (verb == "step") {
    e.paused = false;
    e.single_step = true;
    e.state = e.wait == WaitKind::kPrompt ? ProcedureState::kPrompting : ProcedureState::kWaiting;
    e.UpdateNextWake();
    e.Log("single step: runs to the next step or wait, then pauses");
    return "procedure " + e.name + ": running to the next step or wait";
  }
  if (verb == "abort") {
    const std::string where = e.Location(e.co);
    e.Stop(ProcedureState::kAborted, StopKind::kAborted, "aborted by the operator at " + where, {});
    return "procedure " + e.name + " aborted";
  }
  throw std::invalid_argument("proc: unknown verb " + util::EchoValue(verb) + " (pause, resume, step, abort)");
}

void ProcedureEngine::AnswerPrompt(const std::string& answer) {
  Impl& e = *impl_;
  if (!e.active() || e.wait != WaitKind::kPrompt || e.ready) throw std::invalid_argument("no prompt is open");
  const std::string a = answer.empty() ? e.prompt.default_answer : answer;
  if (e.prompt.kind == "confirm") {
    if (a != "yes" && a != "y" && a != "no" && a != "n" && a != "true" && a != "false" && a != "1" && a != "0" &&
        a != "ok") {
      throw std::invalid_argument("answer yes or no");
    }
  } else if (!e.prompt_choices.empty() &&
             std::find(e.prompt_choices.begin(), e.prompt_choices.end(), a) == e.prompt_choices.end()) {
    std::string list;
    for (const std::string& c : e.prompt_choices) list += (list.empty() ? "" : ", ") + c;
    throw std::invalid_argument("answer one of " + list);
  }
  e.prompt_answer = a;
  e.Log(e.prompt.kind + " " + e.prompt.key + ": answered " + a + " by the operator");
  e.prompts_log.push_back(e.prompt.key + ": " + a + " (operator)");
  e.MarkReady(e.session.time());
}

std::string ProcedureEngine::AnswerPrompt(const std::string& key, const std::string& value) {
  // The operator line for this key has run: a later prompt of the key no longer waits for
  // it, in whichever procedure (each engine keeps its own copy of the scheduled answers).
  ProcedureEngine* target = nullptr;
  std::vector<ProcedureEngine*> all{this};
  for (const auto& l : live_) all.push_back(l.get());
  for (ProcedureEngine* engine : all) {
    Impl& e = *engine->impl_;
    for (size_t i = 0; i < e.options.scheduled_answers.size(); ++i) {
      if (!e.scheduled_answer_done[i] && e.options.scheduled_answers[i].second == key) {
        e.scheduled_answer_done[i] = true;
        break;
      }
    }
    if (target == nullptr && e.active() && e.wait == WaitKind::kPrompt && !e.ready && e.prompt.key == key) target = engine;
  }
  if (target == nullptr) throw std::invalid_argument("no prompt " + util::EchoValue(key) + " is open");
  target->AnswerPrompt(value);
  const Impl& e = *target->impl_;
  return e.prompt.kind + " " + key + ": answered " + e.prompt_answer;
}

ProcedureView ProcedureEngine::View() const {
  const Impl& e = *impl_;
  ProcedureView v;
  v.name = e.name;
  v.path = e.path;
  v.state = e.state;
  switch (e.state) {
    case ProcedureState::kNone: v.state_text = "no procedure"; break;
    case ProcedureState::kRunning: v.state_text = "running"; break;
    case ProcedureState::kWaiting:
    case ProcedureState::kPrompting: v.state_text = WaitText(e); break;
    case ProcedureState::kPaused: v.state_text = "paused (" + WaitText(e) + ")"; break;
    case ProcedureState::kFinished: v.state_text = ProcedureOutcome(e.state, e.checks_failed); break;
    case ProcedureState::kFailed: v.state_text = "failed: " + e.error; break;
    case ProcedureState::kAborted: v.state_text = e.error; break;
  }
  v.current_line = e.current_line;
  v.current_step = e.current_step;
  v.steps = e.steps;
  v.source_lines = e.source_lines;
  v.prompt = e.prompt;
  v.prompt.active = e.wait == WaitKind::kPrompt && !e.ready && e.active();
  v.error = e.error;
  v.wake_time_s = std::isfinite(e.next_wake) ? e.next_wake : 0.0;
  v.outcome = ProcedureOutcome(e.state, e.checks_failed);
  v.checks_passed = e.checks_passed;
  v.checks_failed = e.checks_failed;
  return v;
}

nlohmann::ordered_json ProcedureEngine::Summary() const {
  nlohmann::ordered_json out = {{"procedure", ProcedureSummaryOf(*impl_)}};
  if (!live_.empty()) {  // issue 29: the live procedures, in the order they started
    nlohmann::ordered_json live = nlohmann::ordered_json::array();
    for (const auto& l : live_) live.push_back(ProcedureSummaryOf(*l->impl_));
    out["procedures"] = std::move(live);
  }
  return out;
}

}  // namespace tiltops::scripting
