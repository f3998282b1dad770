// The procedure API: watchdogs (watchdog(fn [, opts]), watchdog.stop(id)).
#include "scripting/api_support.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "control/session.hpp"

namespace tiltops::scripting {

namespace {


// watchdog(fn [, {period_s = 0, name = "..."}]) -> id: fn runs every telemetry frame (or
// every period_s) while the procedure is active, also while it is paused or waiting.
int L_watchdog_call(lua_State* L) {
  // (self, fn, opts)
  luaL_checktype(L, 2, LUA_TFUNCTION);
  double period = 0.0;
  const char* name = "watchdog";
  if (!lua_isnoneornil(L, 3)) {
    luaL_checktype(L, 3, LUA_TTABLE);
    if (lua_getfield(L, 3, "period_s") != LUA_TNIL) period = luaL_checknumber(L, -1);
    if (lua_getfield(L, 3, "name") != LUA_TNIL) name = luaL_checkstring(L, -1);
  }
  if (!(period >= 0.0) || !std::isfinite(period)) return luaL_error(L, "watchdog: period_s must be >= 0");
  EngineState* e = EngineOf(L);
  if (!e->active()) return luaL_error(L, "watchdog: no procedure is running");
  // Stopped ones go now unless the watchdogs are running (RunWatchdogs removes them after).
  if (!e->in_callback) std::erase_if(e->watchdogs, [](const Watchdog& w) { return w.fn_ref == LUA_NOREF; });
  if (std::count_if(e->watchdogs.begin(), e->watchdogs.end(), [](const Watchdog& w) { return w.fn_ref != LUA_NOREF; }) >=
      static_cast<std::ptrdiff_t>(kMaxWatchdogs)) {
    return luaL_error(L, "watchdog: at most %d watchdogs at a time", static_cast<int>(kMaxWatchdogs));
  }
  lua_pushvalue(L, 2);
  const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
  int id = 0;
  ErrorText err;
  {
    try {
      e->CountCreated(Created::kEvent);
      Watchdog w;
      w.id = id = e->next_watchdog_id++;
      w.fn_ref = ref;
      w.period_s = period;
      w.next_t = e->session.time();
      w.name = name;
      e->watchdogs.push_back(w);
      e->Log(fmt::format("watchdog {} '{}' armed (every {})", id, name, period > 0 ? fmt::format("{:.0f} s", period).c_str() : "frame"));
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "watchdog: %s", err.text);
  lua_pushinteger(L, id);
  return 1;
}

int L_watchdog_stop(lua_State* L) {
  const lua_Integer id = luaL_checkinteger(L, 1);
  EngineState* e = EngineOf(L);
  bool found = false;
  for (Watchdog& w : e->watchdogs) {
    if (w.id == id && w.fn_ref != LUA_NOREF) {
      luaL_unref(L, LUA_REGISTRYINDEX, w.fn_ref);
      w.fn_ref = LUA_NOREF;  // removed by the engine after the frame
      found = true;
    }
  }
  lua_pushboolean(L, found);
  return 1;
}


const ApiFunction kWatchdog[] = {
    {"stop", L_watchdog_stop, "(id)", "Stops watchdog `id`."},
};

}  // namespace

const ApiLibrary& WatchdogLibrary() {
  static const ApiLibrary lib{"watchdog", kWatchdog, "Watchdogs", "",
                              L_watchdog_call, "(fn [, {period_s = 0, name = \"...\"}])",
                              "Runs `fn()` every telemetry frame (or every `period_s`) while the procedure is "
                              "active, also while it waits or is paused; returns its id. It may hold or release "
                              "commanding, send commands, check, log or `abort`; it may not wait."};
  return lib;
}

}  // namespace tiltops::scripting
