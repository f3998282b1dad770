// The primitives under the procedure prelude (procedure_prelude.lua, embedded at build
// time): the step record, sticky stops that pcall cannot swallow, the traceback of a step.
#include "scripting/api_support.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "control/session.hpp"
#include "scripting/procedure_prelude.hpp"  // generated: kPreludeSource

namespace tiltops::scripting {
namespace {

// --------------------------------------------------------------------------- prelude helpers

// P.rethrow(...): after a pcall/xpcall/coroutine.resume, re-raises a pending fatal stop
// (require_that, abort, an endless loop) so that it cannot be caught; else returns its args.
int P_rethrow(lua_State* L) {
  EngineState* e = EngineOf(L);
  if (!e->fatal.empty()) {
    lua_pushstring(L, e->fatal.c_str());
    return lua_error(L);
  }
  return lua_gettop(L);
}

// P.traceback(msg): xpcall message handler of step(): keeps the traceback for the engine.
int P_traceback(lua_State* L) {
  EngineState* e = EngineOf(L);
  const char* msg = lua_tostring(L, 1);
  if (msg == nullptr) {
    if (luaL_getmetafield(L, 1, "__tostring") != LUA_TNIL) {
      lua_pop(L, 1);
      msg = luaL_tolstring(L, 1, nullptr);  // its __tostring
    } else {
      char text[kMaxErrorText];
      DescribeErrorObject(L, 1, text, sizeof text);  // its fields, never an address
      msg = lua_pushstring(L, text);
    }
  }
  if (std::strlen(msg) > kMaxLogLine) {  // cut like a log line
    lua_pushlstring(L, msg, kMaxLogLine);
    lua_pushliteral(L, "… (cut)");
    lua_concat(L, 2);
    msg = lua_tostring(L, -1);
  }
  luaL_traceback(L, L, msg, 1);  // stack: [err, ..., tb]
  {
    try {
      e->step_error = msg;
      e->step_traceback = lua_tostring(L, -1);
    } catch (const std::exception&) {
    }
  }
  lua_pop(L, 1);
  lua_pushstring(L, msg);
  return 1;
}

int StepBeginCont(lua_State* L, int /*status*/, lua_KContext ctx) {
  lua_pushinteger(L, static_cast<lua_Integer>(ctx));
  return 1;
}

// P.step_begin(name) -> index. Single-stepping pauses here, before the step runs.
int P_step_begin(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  EngineState* e = EngineOf(L);
  if (e == nullptr || L != e->co) return luaL_error(L, "step: only the procedure body has steps");
  int index = 0;
  bool pause = false;
  ErrorText err;
  {
    try {
      e->CountCreated(Created::kEvent);
      const double t = e->session.time();
      auto it = std::find_if(e->steps.begin(), e->steps.end(), [&](const StepStatus& s) { return s.name == name; });
      if (it != e->steps.end() && std::find(e->open_steps.begin(), e->open_steps.end(), it - e->steps.begin()) == e->open_steps.end()) {
        *it = StepStatus{name, StepStatus::State::kRunning, t, 0.0, {}};  // a step run again
      } else {
        e->CountCreated(Created::kStep);
        e->steps.push_back(StepStatus{name, StepStatus::State::kRunning, t, 0.0, {}});
        it = e->steps.end() - 1;
      }
      index = static_cast<int>(it - e->steps.begin());
      e->open_steps.push_back(index);
      e->current_step = name;
      e->Log(std::string("step '") + name + "' started");
      if (e->single_step) {
        e->BeginWait(WaitKind::kStepPause, t, name);
        pause = true;
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "step: %s", err.text);
  if (pause) return lua_yieldk(L, 0, index, StepBeginCont);
  return StepBeginCont(L, LUA_OK, index);
}

// P.step_end(index, ok [, message [, as_check]]) -> whether the step passed (no failed check in it)
int P_step_end(lua_State* L) {
  const lua_Integer index = luaL_checkinteger(L, 1);
  const bool ok = lua_toboolean(L, 2) != 0;
  const char* message = luaL_optstring(L, 3, "");
  const bool as_check = lua_toboolean(L, 4) != 0;
  EngineState* e = EngineOf(L);
  if (index < 0 || index >= static_cast<lua_Integer>(e->steps.size())) return luaL_error(L, "step: bad index");
  ErrorText err;
  bool passed = false;
  {
    try {
      StepStatus& s = e->steps[static_cast<size_t>(index)];
      // Issue 29: a body that returned after a failed check did not pass: ✗, with the count.
      const bool failed_checks = ok && s.checks_failed > 0;
      s.state = ok && !failed_checks ? StepStatus::State::kPassed : StepStatus::State::kFailed;
      s.t_end_s = e->session.time();
      s.message = failed_checks ? std::to_string(s.checks_failed) + " check(s) failed" : std::string(message);
      passed = s.state == StepStatus::State::kPassed;
      std::erase(e->open_steps, static_cast<int>(index));
      e->current_step = e->open_steps.empty() ? "" : e->steps[static_cast<size_t>(e->open_steps.back())].name;
      if (passed) {
        e->Log("step '" + s.name + "' done");
      } else if (failed_checks) {
        e->LogError("step '" + s.name + "' done with " + s.message);
      } else {
        e->LogError("step '" + s.name + "' failed: " + message);
        if (as_check) {
          e->session.RecordCheck(e->name, false, "step '" + s.name + "': " + message, false);
          ++e->checks_failed;
          for (int i : e->open_steps) ++e->steps[static_cast<size_t>(i)].checks_failed;  // the enclosing steps
        }
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "step: %s", err.text);
  lua_pushboolean(L, passed ? 1 : 0);
  return 1;
}

// P.raise(err): re-raises a step's error as the procedure's, keeping step()'s traceback.
int P_raise(lua_State* L) {
  lua_settop(L, 1);
  return lua_error(L);
}

// P.precondition_result(text, ok): a failed precondition stops the procedure before it runs.
int P_precondition_result(lua_State* L) {
  const char* text = luaL_checkstring(L, 1);
  const bool ok = lua_toboolean(L, 2) != 0;
  lua_pushfstring(L, "precondition: %s", text);
  RecordCheck(L, ok, lua_tostring(L, -1), !ok);
  if (!ok) return RaiseFatal(L, StopKind::kCheck, 2, "precondition not met: %s", text);
  return 0;
}

int P_log(lua_State* L) { return LogText(L); }

// P.is_engines(co): the procedure's own coroutine, which only the engine may resume.
int P_is_engines(lua_State* L) {
  lua_pushboolean(L, lua_type(L, 1) == LUA_TTHREAD && lua_tothread(L, 1) == EngineOf(L)->co);
  return 1;
}


const luaL_Reg kPrimitives[] = {{"rethrow", P_rethrow},
                                {"traceback", P_traceback},
                                {"step_begin", P_step_begin},
                                {"step_end", P_step_end},
                                {"raise", P_raise},
                                {"precondition_result", P_precondition_result},
                                {"log", P_log},
                                {"is_engines", P_is_engines},
                                {nullptr, nullptr}};

}  // namespace

int RunPrelude(lua_State* L, int api_index, bool keep_docs) {
  const int api = lua_absindex(L, api_index);
  if (LoadText(L, kPreludeSource, kPreludeName) != LUA_OK) lua_error(L);  // stack: [..., prelude]
  lua_pushvalue(L, api);
  luaL_newlib(L, kPrimitives);        // stack: [..., prelude, api, P]
  lua_call(L, 2, keep_docs ? 1 : 0);  // stack: [...] or [..., docs]
  return keep_docs ? 1 : 0;
}

}  // namespace tiltops::scripting
