// See sandbox.hpp. The C functions here make Lua API calls only, except where a scope with
// a try is marked: no C++ object with a destructor is alive when a Lua call can raise.
#include "scripting/sandbox.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "scripting/lua_util.hpp"
#include "scripting/signal_guard.hpp"

namespace tiltops::scripting {
namespace {

// Registry key of the RunLimits of the running code: its address is unique.
const char kLimitsKey = 0;
// Registry key of the weak-keyed set of read-only tables (RegisterReadOnly).
const char kReadOnlyKey = 0;

RunLimits* LimitsOf(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kLimitsKey);
  auto* limits = static_cast<RunLimits*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return limits;
}

// The message handler xpcall really gets: upvalue 1 the handler the code gave. Lua calls the
// handler of an error before it unwinds, and an error raised by a hook reaches it with hooks
// still off (ldo.c's luaD_hook restores them only when the hook returns): a handler in Lua
// would then run beyond every limit. Once the limits tripped, the message passes unhandled.
int GuardedHandler(lua_State* L) {
  const RunLimits* limits = LimitsOf(L);
  if (limits != nullptr && limits->exceeded) return lua_gettop(L);  // the limit's message, as it is
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

int XpcallCont(lua_State* L, int /*status*/, lua_KContext /*ctx*/) { return lua_gettop(L); }

// xpcall(f, handler, ...) with the handler wrapped by GuardedHandler; upvalue 1 the
// original xpcall. A continuation: f may yield (a procedure's step() waits inside one).
int XpcallGuarded(lua_State* L) {
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  lua_pushcclosure(L, GuardedHandler, 1);
  lua_replace(L, 2);                       // stack: [f, guarded, args...]
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);                        // stack: [xpcall, f, guarded, args...]
  lua_callk(L, lua_gettop(L) - 1, LUA_MULTRET, 0, XpcallCont);
  return XpcallCont(L, LUA_OK, 0);
}

// setmetatable(t, mt) without finalizers: Lua runs __gc with hooks off (lgc.c's GCTM), at any
// allocation and all of them at lua_close, so no budget could stop an endless loop there.
// Lua marks a table for finalization in setmetatable, by a raw look at mt.__gc; a __gc added
// to mt later is never called. The original setmetatable is upvalue 1.
int SetMetatableNoGc(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    const int gc = lua_rawget(L, 2);
    lua_pop(L, 1);
    if (gc != LUA_TNIL) {
      return luaL_error(L, "setmetatable: __gc finalizers are not allowed in the sandbox (Lua runs them "
                           "outside every time and instruction limit)");
    }
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// Whether the value at idx is a table registered by RegisterReadOnly.
bool IsReadOnlyTable(lua_State* L, int idx) {
  if (lua_type(L, idx) != LUA_TTABLE) return false;
  idx = lua_absindex(L, idx);
  if (lua_rawgetp(L, LUA_REGISTRYINDEX, &kReadOnlyKey) != LUA_TTABLE) {  // stack: [..., set]
    lua_pop(L, 1);
    return false;
  }
  lua_pushvalue(L, idx);
  const bool ro = lua_rawget(L, -2) != LUA_TNIL;  // stack: [..., set, flag]
  lua_pop(L, 2);
  return ro;
}

// rawset(t, k, v) that refuses the read-only tables: rawset bypasses __newindex, the only
// guard a table proxy has. The original rawset is upvalue 1.
int RawsetGuarded(lua_State* L) {
  if (IsReadOnlyTable(L, 1)) {
    const char* key = lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : luaL_typename(L, 2);
    return luaL_error(L, "rawset: the table is read-only (cannot set '%s')", key);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// load(chunk [, chunkname [, mode [, env]]]) with mode forced to "t". The original load is
// upvalue 1; the number of arguments is kept so that an absent env stays absent.
int LoadTextOnly(lua_State* L) {
  int nargs = lua_gettop(L);
  if (nargs < 3) {
    lua_settop(L, 2);          // stack: [chunk, chunkname|nil]
    lua_pushliteral(L, "t");   // stack: [chunk, chunkname, "t"]
    nargs = 3;
  } else {
    lua_pushliteral(L, "t");
    lua_replace(L, 3);         // stack: [chunk, chunkname, "t", env?]
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);  // stack: [load, chunk, chunkname, "t", env?]
  lua_call(L, nargs, LUA_MULTRET);  // load reports syntax errors as (nil, msg), never raises them
  return lua_gettop(L);
}

// string.find/match/gmatch/gsub(s, pattern, ...) with the cost bound of PatternCost. The
// original function is upvalue 1, its name upvalue 2. find with plain = true is linear.
int GuardedMatch(lua_State* L) {
  if (lua_type(L, 1) == LUA_TSTRING && lua_type(L, 2) == LUA_TSTRING &&
      !(std::strcmp(lua_tostring(L, lua_upvalueindex(2)), "find") == 0 && lua_toboolean(L, 4))) {
    std::size_t ns = 0, np = 0;
    const char* s = lua_tolstring(L, 1, &ns);
    const char* p = lua_tolstring(L, 2, &np);
    const double cost = PatternCost(std::string_view(s, ns), std::string_view(p, np));
    if (cost > kMaxPatternCost) {
      char text[300];
      std::snprintf(text, sizeof text,
                    "string.%s: pattern too costly for a subject of %zu bytes (up to %.3g backtracking "
                    "steps, at most %.3g: fewer quantifiers, or a plain find)",
                    lua_tostring(L, lua_upvalueindex(2)), ns, cost, kMaxPatternCost);
      return luaL_error(L, "%s", text);
    }
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// __index of strict globals: (globals, key); upvalue 1 the handler, which returns the
// message to raise (or nil: the name reads as nil). The VM calls this from the code that
// read the name, so luaL_error's level 1 is that code's "file:line:".
int UndefinedIndex(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushvalue(L, 1);
  lua_pushvalue(L, 2);
  lua_call(L, 2, 1);  // stack: [globals, key, message|nil]
  if (lua_isnil(L, -1)) return 1;
  return luaL_error(L, "%s", lua_tostring(L, -1));
}

// __newindex of a guarded _ENV: (env, key, value); upvalue 1: the globals.
int GuardedNewIndex(lua_State* L) {
  if (lua_type(L, 2) == LUA_TSTRING) {
    lua_pushvalue(L, 2);
    if (lua_rawget(L, lua_upvalueindex(1)) != LUA_TNIL) {
      return luaL_error(L, "cannot assign to '%s': it is part of the procedure API (use a local of another name)",
                        lua_tostring(L, 2));
    }
    lua_pop(L, 1);
  }
  lua_settop(L, 3);
  lua_rawset(L, 1);
  return 0;
}


// The level whose "file:line:" names the offending code: 0, or the innermost frame with a
// line that is not in limits.skip_chunk.
int WhereLevel(lua_State* L, const RunLimits& limits) {
  if (limits.skip_chunk.empty()) return 0;
  lua_Debug ar;
  for (int level = 0; lua_getstack(L, level, &ar) != 0; ++level) {
    if (lua_getinfo(L, "Sl", &ar) != 0 && ar.currentline > 0 && limits.skip_chunk != ar.source) return level;
  }
  return 0;
}

// Instructions between two looks at the budget: kLimitHookChunk, or fewer for a smaller
// limit (without an instruction limit the hook still looks at the clock and for signals).
long long HookPeriod(const RunLimits& limits) {
  if (limits.max_instructions <= 0) return kLimitHookChunk;
  return std::min<long long>(kLimitHookChunk, limits.max_instructions);
}

void LimitHook(lua_State* L, lua_Debug* /*ar*/) {
  RunLimits* limits = LimitsOf(L);
  if (limits == nullptr) return;
  char what[160] = {0};  // the reason, formatted before any Lua call can raise
  if (!limits->exceeded) {
    limits->used += HookPeriod(*limits);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - limits->started).count();
    if (limits->max_instructions > 0 && limits->used >= limits->max_instructions) {
      std::snprintf(what, sizeof what, "exceeded %lld Lua instructions", limits->max_instructions);
    } else if (limits->max_wall_s > 0.0 && wall_s > limits->max_wall_s) {
      std::snprintf(what, sizeof what, "ran for more than %g s of wall time", limits->max_wall_s);
    } else if (limits->memory_is_fatal && TakeRefusedAllocation(L)) {
      std::snprintf(what, sizeof what, "exceeded its memory limit of %zu MiB", limits->memory_limit_bytes >> 20);
    } else if (const int sig = SignalGuard::pending(); sig != 0) {
      limits->interrupted = sig;
      std::snprintf(what, sizeof what, "was interrupted by %s", SignalGuard::Name(sig));
    } else {
      return;
    }
    limits->exceeded = true;
    std::memcpy(limits->reason, what, sizeof what);
  } else {
    std::memcpy(what, limits->reason, sizeof what);  // raised again: the same message
  }
  // From now on fire at every instruction: the first instruction outside the innermost
  // pcall raises again, so that a pcall cannot run the loop on.
  lua_sethook(L, LimitHook, LUA_MASKCOUNT, 1);
  luaL_where(L, WhereLevel(L, *limits));  // "file.lua:12: "
  if (limits->interrupted != 0) {
    lua_pushfstring(L, "%s %s", limits->what.c_str(), what);
  } else {
    lua_pushfstring(L, "%s %s%s (an endless loop?)", limits->what.c_str(), what, limits->suffix.c_str());
  }
  lua_concat(L, 2);
  if (limits->on_exceeded != nullptr) {
    try {
      limits->on_exceeded(limits->ctx, lua_tostring(L, -1));
    } catch (const std::exception&) {
    }
  }
  lua_error(L);
}

}  // namespace

void OpenSandboxLibs(lua_State* L) {
  // linit.c's list, minus io, os, package and debug.
  static constexpr luaL_Reg kLibs[] = {
      {LUA_GNAME, luaopen_base},          {LUA_COLIBNAME, luaopen_coroutine},
      {LUA_TABLIBNAME, luaopen_table},    {LUA_STRLIBNAME, luaopen_string},
      {LUA_MATHLIBNAME, luaopen_math},    {LUA_UTF8LIBNAME, luaopen_utf8},
  };
  for (const luaL_Reg& lib : kLibs) {
    luaL_requiref(L, lib.name, lib.func, 1);
    lua_pop(L, 1);
  }
  lua_pushglobaltable(L);  // stack: [_G]
  lua_pushnil(L);
  lua_setfield(L, -2, "dofile");
  lua_pushnil(L);
  lua_setfield(L, -2, "loadfile");
  lua_getfield(L, -1, "load");               // stack: [_G, load]
  lua_pushcclosure(L, LoadTextOnly, 1);      // stack: [_G, LoadTextOnly]
  lua_setfield(L, -2, "load");               // stack: [_G]
  lua_getfield(L, -1, "setmetatable");
  lua_pushcclosure(L, SetMetatableNoGc, 1);
  lua_setfield(L, -2, "setmetatable");
  lua_getfield(L, -1, "rawset");
  lua_pushcclosure(L, RawsetGuarded, 1);
  lua_setfield(L, -2, "rawset");
  lua_getfield(L, -1, "xpcall");
  lua_pushcclosure(L, XpcallGuarded, 1);
  lua_setfield(L, -2, "xpcall");
  lua_getfield(L, -1, "string");             // stack: [_G, string]
  for (const char* name : {"find", "match", "gmatch", "gsub"}) {
    lua_getfield(L, -1, name);               // stack: [_G, string, f]
    lua_pushstring(L, name);
    lua_pushcclosure(L, GuardedMatch, 2);    // stack: [_G, string, guarded]
    lua_setfield(L, -2, name);
  }
  lua_pop(L, 2);
}

int LoadText(lua_State* L, std::string_view source, const std::string& chunkname) {
  return luaL_loadbufferx(L, source.data(), source.size(), chunkname.c_str(), "t");
}

void MakeStrictGlobals(lua_State* L, int globals_index, lua_CFunction undefined, const char* name) {
  const int globals = lua_absindex(L, globals_index);
  lua_createtable(L, 0, 2);                      // stack: [mt]
  lua_pushcfunction(L, undefined);
  lua_pushcclosure(L, UndefinedIndex, 1);        // stack: [mt, index]
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, name);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, globals);                  // stack: []
}

void PushStrictEnv(lua_State* L, int globals_index, bool guard_globals) {
  const int globals = lua_absindex(L, globals_index);
  lua_newtable(L);                               // stack: [env]
  lua_createtable(L, 0, 3);                      // stack: [env, mt]
  lua_pushvalue(L, globals);
  lua_setfield(L, -2, "__index");                // reads fall through to the globals
  if (guard_globals) {
    lua_pushvalue(L, globals);
    lua_pushcclosure(L, GuardedNewIndex, 1);     // stack: [env, mt, newindex]
    lua_setfield(L, -2, "__newindex");
    lua_pushliteral(L, "procedure environment");
    lua_setfield(L, -2, "__metatable");
  }
  lua_setmetatable(L, -2);                       // stack: [env]
}

void RegisterReadOnly(lua_State* L, int idx) {
  idx = lua_absindex(L, idx);
  if (lua_rawgetp(L, LUA_REGISTRYINDEX, &kReadOnlyKey) != LUA_TTABLE) {  // stack: [..., set?]
    lua_pop(L, 1);
    lua_createtable(L, 0, 16);                // stack: [..., set]
    lua_createtable(L, 0, 1);
    lua_pushliteral(L, "k");
    lua_setfield(L, -2, "__mode");            // weak keys: a dropped proxy goes
    lua_setmetatable(L, -2);
    lua_pushvalue(L, -1);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kReadOnlyKey);
  }
  lua_pushvalue(L, idx);
  lua_pushboolean(L, 1);
  lua_rawset(L, -3);                          // stack: [..., set]
  lua_pop(L, 1);
}

bool IsReadOnly(lua_State* L, int idx) { return IsReadOnlyTable(L, idx); }

void ArmLimits(lua_State* thread, RunLimits* limits, bool reset) {
  const auto now = std::chrono::steady_clock::now();
  if (reset || limits->started == std::chrono::steady_clock::time_point{}) {
    limits->used = 0;
    limits->exceeded = false;
    limits->interrupted = 0;
    limits->started = now;
  } else if (limits->paused != std::chrono::steady_clock::time_point{}) {
    limits->started += now - limits->paused;  // the pause is not the code's time
  }
  limits->paused = {};
  TakeRefusedAllocation(thread);  // a refusal before this run is not this run's
  lua_pushlightuserdata(thread, limits);
  lua_rawsetp(thread, LUA_REGISTRYINDEX, &kLimitsKey);
  const long long count = limits->exceeded ? 1 : HookPeriod(*limits);
  lua_sethook(thread, LimitHook, LUA_MASKCOUNT, static_cast<int>(count));
}

void DisarmLimits(lua_State* thread) { lua_sethook(thread, nullptr, 0, 0); }

void PauseLimits(RunLimits* limits) { limits->paused = std::chrono::steady_clock::now(); }

int RunDataChunk(lua_State* L, RunLimits& limits, const std::string& file) {
  if (limits.max_wall_s <= 0.0) limits.max_wall_s = kDataFileWall_s;
  limits.memory_is_fatal = true;
  ArmLimits(L, &limits);
  const int status = ProtectedCall(L, 0, 1);
  DisarmLimits(L);
  if (limits.interrupted != 0) {
    throw Interrupted(limits.interrupted, limits.what + " " + file + ": interrupted by " +
                                              SignalGuard::Name(limits.interrupted) + " while it ran");
  }
  return status;
}

double PatternCost(std::string_view subject, std::string_view pattern) {
  const double n1 = static_cast<double>(subject.size()) + 1.0;
  std::size_t i = 0;
  double cost = 1.0;
  if (!pattern.empty() && pattern[0] == '^') {
    i = 1;  // anchored: one start
  } else {
    cost = n1;
  }
  // Walks single-character classes (x, %x, [set], .) and what follows each.
  while (i < pattern.size() && cost <= 1e300) {
    const char c = pattern[i];
    std::size_t end = i + 1;
    if (c == '%') {
      if (i + 1 < pattern.size() && (pattern[i + 1] == 'b')) {  // %bxy: linear scan
        i += 4;
        continue;
      }
      if (i + 1 < pattern.size() && pattern[i + 1] == 'f') {  // %f[set]: no repetition
        end = i + 2;
        if (end < pattern.size() && pattern[end] == '[') {
          ++end;
          if (end < pattern.size() && pattern[end] == '^') ++end;
          if (end < pattern.size()) ++end;  // a ']' first is literal
          while (end < pattern.size() && pattern[end] != ']') end += pattern[end] == '%' ? 2 : 1;
          ++end;
        }
        i = end;
        continue;
      }
      end = i + 2;
    } else if (c == '[') {
      end = i + 1;
      if (end < pattern.size() && pattern[end] == '^') ++end;
      if (end < pattern.size()) ++end;  // a ']' first is literal
      while (end < pattern.size() && pattern[end] != ']') end += pattern[end] == '%' ? 2 : 1;
      ++end;
    } else if (c == '(' || c == ')' || c == '$') {
      i = end;
      continue;
    }
    if (end < pattern.size()) {
      const char q = pattern[end];
      if (q == '?') {
        cost *= 2.0;
        ++end;
      } else if (q == '*' || q == '+' || q == '-') {
        cost *= n1;
        ++end;
      }
    }
    i = end;
  }
  return cost;
}

}  // namespace tiltops::scripting
