// Helpers of the procedure API's binding files (api_support.hpp).
#include "scripting/api_support.hpp"

#include "util/time_grammar.hpp"

#include <cmath>
#include <cstring>

#include "control/operator_language.hpp"
#include "control/session.hpp"

namespace tiltops::scripting {
namespace {

int ReadOnlyNewIndex(lua_State* L) {
  // upvalue 1: the table's name
  const char* key = lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : luaL_typename(L, 2);
  return luaL_error(L, "'%s' is read-only (cannot set '%s')", lua_tostring(L, lua_upvalueindex(1)), key);
}

// The iterator of pairs(proxy): (proxy, key) -> the real table's next pair; upvalue 1: the
// real table, which never leaves C (the `next, t, nil` of a plain __pairs would hand the
// procedure the writable table behind the proxy).
int ReadOnlyNext(lua_State* L) {
  lua_settop(L, 2);
  if (lua_next(L, lua_upvalueindex(1)) != 0) return 2;  // stack: [proxy, key, value]
  lua_pushnil(L);
  return 1;
}

int ReadOnlyPairs(lua_State* L) {
  // upvalue 1: the real table. pairs(proxy) iterates it.
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushcclosure(L, ReadOnlyNext, 1);
  lua_pushvalue(L, 1);
  lua_pushnil(L);
  return 3;
}

int ReadOnlyLen(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(lua_rawlen(L, lua_upvalueindex(1))));
  return 1;
}

}  // namespace

EngineState* EngineOf(lua_State* L) {
  EngineState* impl = nullptr;
  std::memcpy(&impl, lua_getextraspace(L), sizeof impl);
  return impl;
}

void SetEngineOf(lua_State* L, EngineState* impl) {
  std::memcpy(lua_getextraspace(L), &impl, sizeof impl);
}

void RequireProcedureBody(lua_State* L, EngineState* e, const char* what) {
  if (e == nullptr || L != e->co) {
    luaL_error(L, "%s: only the procedure body can %s (not a watchdog, a wait_for condition or a coroutine of its own)",
               what, std::strcmp(what, "ask") == 0 || std::strcmp(what, "confirm") == 0 ? "prompt" : "wait");
  }
}

double TimeArg(lua_State* L, int idx, const char* what) {
  EngineState* e = EngineOf(L);
  const int type = lua_type(L, idx);
  if (type == LUA_TNUMBER) {
    const double t = lua_tonumber(L, idx);
    // Within the time grammar's span of the run start (before it too: ref(t) of a past time
    // has a meaning). No C++ object lives here: luaL_error jumps.
    if (!std::isfinite(t) || std::abs(t) > util::kMaxDuration_s) {
      luaL_error(L, "%s: time must be finite and within ±3650 d (±315360000 s) of the run start, got %f", what, t);
    }
    return t;
  }
  if (type == LUA_TSTRING) {
    const char* s = lua_tostring(L, idx);
    double t = 0.0;
    ErrorText err;
    {
      try {
        t = util::ParseTimeTag(s, e->session.time());  // the one time grammar
      } catch (const std::exception& ex) {
        err.From(ex);
      }
    }
    if (err.set) luaL_error(L, "%s: %s", what, err.text);
    return t;
  }
  luaL_error(L, "%s: expected a time (seconds since the start, or a tag such as \"+30m\", \"1d06:00:00\"), got %s",
             what, luaL_typename(L, idx));
  return 0.0;
}

double OptTime(lua_State* L, int idx, const char* what) {
  return lua_isnoneornil(L, idx) ? EngineOf(L)->session.time() : TimeArg(L, idx, what);
}

const char* FormatText(lua_State* L, int first) {
  const int top = lua_gettop(L);
  if (top < first || lua_isnil(L, first)) return nullptr;
  if (top == first) return luaL_tolstring(L, first, nullptr);  // pushes
  // The session's own string.format (procedures cannot reach the state's globals).
  lua_getglobal(L, "string");
  lua_getfield(L, -1, "format");
  lua_remove(L, -2);                                            // stack: [..., format]
  for (int i = first; i <= top; ++i) lua_pushvalue(L, i);      // stack: [..., format, fmt, args...]
  lua_call(L, top - first + 1, 1);                              // stack: [..., text]
  return lua_tostring(L, -1);
}

void PushView(lua_State* L, std::string_view v) { lua_pushlstring(L, v.data(), v.size()); }

void SetNumber(lua_State* L, const char* k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}
void SetString(lua_State* L, const char* k, std::string_view v) {
  lua_pushlstring(L, v.data(), v.size());
  lua_setfield(L, -2, k);
}
void SetBool(lua_State* L, const char* k, bool v) {
  lua_pushboolean(L, v);
  lua_setfield(L, -2, k);
}

void MakeReadOnly(lua_State* L, const char* name, lua_CFunction call_fn) {
  const int t = lua_gettop(L);
  lua_newtable(L);                         // stack: [t, proxy]
  lua_createtable(L, 0, 6);                // stack: [t, proxy, mt]
  lua_pushvalue(L, t);
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, name);
  lua_pushcclosure(L, ReadOnlyNewIndex, 1);
  lua_setfield(L, -2, "__newindex");
  lua_pushvalue(L, t);
  lua_pushcclosure(L, ReadOnlyPairs, 1);
  lua_setfield(L, -2, "__pairs");
  lua_pushvalue(L, t);
  lua_pushcclosure(L, ReadOnlyLen, 1);
  lua_setfield(L, -2, "__len");
  lua_pushstring(L, "read-only");
  lua_setfield(L, -2, "__metatable");
  if (call_fn != nullptr) {
    lua_pushcfunction(L, call_fn);
    lua_setfield(L, -2, "__call");
  }
  lua_setmetatable(L, -2);                 // stack: [t, proxy]
  RegisterReadOnly(L, -1);                 // the sandbox's rawset refuses it
  lua_remove(L, t);                        // stack: [proxy]
}

// Read-only all the way down (scenario, nested parameter tables). stack: [t] -> [proxy]
void MakeReadOnlyDeep(lua_State* L, const char* name) {
  const int t = lua_gettop(L);
  lua_pushnil(L);
  while (lua_next(L, t) != 0) {            // stack: [t, k, v]
    if (lua_type(L, -1) == LUA_TTABLE && lua_type(L, -2) == LUA_TSTRING) {
      MakeReadOnlyDeep(L, name);           // stack: [t, k, proxy]
      lua_pushvalue(L, -2);
      lua_insert(L, -2);                   // stack: [t, k, k, proxy]
      lua_rawset(L, t);                    // stack: [t, k]  (replacing an existing key is allowed in lua_next)
    } else {
      lua_pop(L, 1);
    }
  }
  MakeReadOnly(L, name);
}


}  // namespace tiltops::scripting
