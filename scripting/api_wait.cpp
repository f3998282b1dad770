// The procedure API: waits (wait, wait_until, wait_for): each records its wake-up in the
// engine state and yields the coroutine (OpenResty's ngx.sleep).
#include "scripting/api_support.hpp"

#include <cmath>

#include "control/session.hpp"

namespace tiltops::scripting {

namespace {

int L_wait(lua_State* L) {
  const double dt = luaL_checknumber(L, 1);
  EngineState* e = EngineOf(L);
  RequireProcedureBody(L, e, "wait");
  if (!(dt >= 0.0) || !std::isfinite(dt)) return luaL_error(L, "wait: seconds must be finite and >= 0, got %f", dt);
  ErrorText err;
  {
    try {
      e->BeginWait(WaitKind::kTime, e->session.time() + dt, {});
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "wait: %s", err.text);
  return lua_yield(L, 0);
}

int L_wait_until(lua_State* L) {
  const double t = TimeArg(L, 1, "wait_until");
  EngineState* e = EngineOf(L);
  RequireProcedureBody(L, e, "wait");
  if (t <= e->session.time()) return 0;  // already past: no wait
  ErrorText err;
  {
    try {
      e->BeginWait(WaitKind::kTime, t, {});
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "wait_until: %s", err.text);
  return lua_yield(L, 0);
}

int WaitForCont(lua_State* L, int /*status*/, lua_KContext /*ctx*/) {
  lua_pushboolean(L, EngineOf(L)->wait_held);
  return 1;
}

// wait_for(predicate, timeout_s [, text]) -> true when it held, false at the timeout.
int L_wait_for(lua_State* L) {
  luaL_checktype(L, 1, LUA_TFUNCTION);
  const double timeout = luaL_checknumber(L, 2);
  const char* text = luaL_optstring(L, 3, "condition");
  EngineState* e = EngineOf(L);
  RequireProcedureBody(L, e, "wait");
  if (!(timeout >= 0.0)) return luaL_error(L, "wait_for: timeout must be >= 0 s (math.huge: none), got %f", timeout);
  lua_pushvalue(L, 1);
  lua_call(L, 0, 1);  // holds already? (an error in the predicate is the procedure's error)
  if (lua_toboolean(L, -1)) {
    lua_pushboolean(L, 1);
    return 1;
  }
  lua_pop(L, 1);
  lua_pushvalue(L, 1);
  const int ref = luaL_ref(L, LUA_REGISTRYINDEX);  // anchored until the wait ends
  ErrorText err;
  {
    try {
      e->pred_ref = ref;
      e->BeginWait(WaitKind::kPredicate, e->session.time() + timeout, text);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "wait_for: %s", err.text);
  return lua_yieldk(L, 0, 0, WaitForCont);
}


const ApiFunction kWaitGlobals[] = {
    {"wait", L_wait, "(s)",
     "Waits `s` simulated seconds (`wait(0)`: lets the session run what is due now; less than a telemetry "
     "period lasts one period). NaN, negative and infinite waits are refused."},
    {"wait_until", L_wait_until, "(t)", "Waits until a time or time tag; returns at once if it has passed."},
    {"wait_for", L_wait_for, "(pred, timeout_s [, text])",
     "Evaluates `pred()` now and at every telemetry frame; returns true when it holds, false at the timeout "
     "(`math.huge`: none). `text` is what the console shows."},
};

}  // namespace

const ApiLibrary& WaitGlobals() {
  static const ApiLibrary lib{nullptr, kWaitGlobals, "Waiting",
                              "A procedure is a coroutine: a wait records what it waits for and yields; the "
                              "session resumes it at that simulated time. Only the procedure body waits: a "
                              "watchdog or a `wait_for` predicate that calls `wait` is an error."};
  return lib;
}

}  // namespace tiltops::scripting
