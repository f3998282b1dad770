// The procedure API: checks and the log (check, require_that, abort, log, print).
#include "scripting/api_support.hpp"

#include "control/session.hpp"

namespace tiltops::scripting {

namespace {
}  // namespace

void RecordCheck(lua_State* L, bool passed, const char* text, bool fatal) {
  EngineState* e = EngineOf(L);
  ErrorText err;
  {
    try {
      e->CountCreated(Created::kEvent);
      e->session.RecordCheck(e->name, passed, text, fatal);
      ++(passed ? e->checks_passed : e->checks_failed);
      // Issue 29: a step in which a check failed is a failed step (✗), whatever its body did.
      if (!passed) {
        for (int i : e->open_steps) ++e->steps[static_cast<size_t>(i)].checks_failed;
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) luaL_error(L, "check: %s", err.text);
}

int RaiseFatal(lua_State* L, StopKind kind, int level, const char* fmt, const char* text) {
  EngineState* e = EngineOf(L);
  luaL_where(L, level);
  lua_pushfstring(L, fmt, text);
  lua_concat(L, 2);  // stack: [..., "file:line: message"]
  {
    try {
      if (e->fatal.empty()) {
        e->fatal = lua_tostring(L, -1);
        e->stop_kind = kind;
      }
    } catch (const std::exception&) {
    }
  }
  return lua_error(L);
}

namespace {

int L_check(lua_State* L) {
  luaL_checkany(L, 1);
  const bool passed = lua_toboolean(L, 1) != 0;
  const char* text = FormatText(L, 2);
  RecordCheck(L, passed, text != nullptr ? text : "(check)", false);
  lua_pushboolean(L, passed);
  return 1;
}

int L_require_that(lua_State* L) {
  luaL_checkany(L, 1);
  const bool passed = lua_toboolean(L, 1) != 0;
  const char* text = FormatText(L, 2);
  if (text == nullptr) text = "(require_that)";
  RecordCheck(L, passed, text, !passed);
  if (!passed) return RaiseFatal(L, StopKind::kCheck, 1, "require_that failed: %s", text);
  lua_pushboolean(L, 1);
  return 1;
}

int L_abort(lua_State* L) {
  const char* text = FormatText(L, 1);
  return RaiseFatal(L, StopKind::kAborted, 1, "aborted: %s", text != nullptr ? text : "(no reason given)");
}

}  // namespace

int LogText(lua_State* L) {
  const char* text = FormatText(L, 1);
  EngineState* e = EngineOf(L);
  ErrorText err;
  {
    try {
      e->CountCreated(Created::kEvent);
      e->Log(text != nullptr ? text : "");
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "log: %s", err.text);
  return 0;
}

namespace {

int L_print(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int i = 1; i <= n; ++i) {
    if (i > 1) luaL_addchar(&b, '\t');
    luaL_tolstring(L, i, nullptr);
    luaL_addvalue(&b);
  }
  luaL_pushresult(&b);
  EngineState* e = EngineOf(L);
  ErrorText err;
  {
    try {
      e->CountCreated(Created::kEvent);
      e->Log(lua_tostring(L, -1));
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "print: %s", err.text);
  return 0;
}


const ApiFunction kCheckGlobals[] = {
    {"check", L_check, "(cond, text, ...)",
     "Records a check, passed when `cond` is true (the summary, events.csv, the exit code), and returns "
     "`cond`; the procedure goes on. `text` is formatted with string.format when arguments follow it."},
    {"require_that", L_require_that, "(cond, text, ...)",
     "As `check`; when `cond` is false the procedure stops, `failed` (exit 1). A pcall cannot catch it."},
    {"abort", L_abort, "(fmt, ...)", "Stops the procedure, `aborted` (exit 1), with the formatted reason."},
    {"log", LogText, "(fmt, ...)", "An event of the procedure (events.csv, the console's log), formatted with "
     "string.format when arguments follow `fmt`."},
    {"print", L_print, "(...)", "As `log`: its arguments converted with tostring, separated by tabs."},
};

}  // namespace

const ApiLibrary& CheckGlobals() {
  static const ApiLibrary lib{nullptr, kCheckGlobals, "Checks and the log",
                              "A stopped procedure stays stopped: `pcall` cannot catch `require_that`, `abort` "
                              "or the endless-loop stop."};
  return lib;
}

}  // namespace tiltops::scripting
