// Scenario step 1: evaluate one file in the sandbox (base, coroutine, table, string, math,
// utf8; IN_LBF predefined; strict globals; a memory cap and the instruction limit) inside
// one protected call, and copy its result into a plain C++ tree with raw, non-raising Lua
// API calls only; then the state is closed.
#include "scripting/scenario_value.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "scripting/lua_util.hpp"
#include "scripting/sandbox.hpp"
#include "sim/units.hpp"
#include "util/echo_value.hpp"
#include "util/input_file.hpp"

namespace tiltops::scripting::scenario {
namespace {

// A scenario is a few hundred instructions and a few kB; these only stop runaway files.
constexpr int kMaxInstructions = 10'000'000;
constexpr std::size_t kMemoryLimitBytes = std::size_t{64} << 20;
constexpr int kMaxTableDepth = 32;

// The undefined-name handler of the scenario's strict globals: (globals, key) -> message.
// Lua API calls only, no C++ objects.
int UndefinedName(lua_State* L) {
  if (lua_type(L, 2) != LUA_TSTRING) {
    lua_pushnil(L);  // a non-name key reads as nil
    return 1;
  }
  lua_pushfstring(L,
                  "undefined global '%s' (a scenario sees IN_LBF and the base, math, "
                  "string, table, utf8 and coroutine libraries)",
                  lua_tostring(L, 2));
  return 1;
}

// Run in protected mode: opens the sandbox and returns the scenario's environment.
// Lua API calls only, no C++ objects: nothing to catch before an error.
int OpenScenarioSandbox(lua_State* L) {
  OpenSandboxLibs(L);
  lua_pushnumber(L, kInLbfToNm);
  lua_setglobal(L, "IN_LBF");
  // A scenario is data: it prints nothing (stdout may belong to the console's screen).
  lua_pushnil(L);
  lua_setglobal(L, "print");
  lua_pushglobaltable(L);                              // stack: [_G]
  MakeStrictGlobals(L, -1, UndefinedName, "scenario globals");
  PushStrictEnv(L, -1, /*guard_globals=*/false);       // stack: [_G, env]
  lua_remove(L, -2);                                   // stack: [env]
  return 1;
}

// Copies the value at idx. Raw access only (lua_next, lua_to*, lua_type on values of the
// right type): none of these raises, so C++ objects are safe here. Throws
// std::invalid_argument for values that are not data.
Value ToValue(lua_State* L, int idx, const std::string& path, int origin, int depth,
              const std::string& file) {
  const auto fail = [&](const std::string& what) {
    return std::invalid_argument("scenario " + file + ": " + what);
  };
  const std::string shown = path.empty() ? "the returned table" : path;
  Value v;
  v.origin = origin;
  switch (lua_type(L, idx)) {
    case LUA_TBOOLEAN:
      v.kind = Value::Kind::kBoolean;
      v.boolean = lua_toboolean(L, idx) != 0;
      return v;
    case LUA_TNUMBER:
      v.kind = Value::Kind::kNumber;
      if (lua_isinteger(L, idx)) {
        v.is_integer = true;
        v.integer = lua_tointeger(L, idx);
        v.number = static_cast<double>(v.integer);
      } else {
        v.number = lua_tonumber(L, idx);
      }
      return v;
    case LUA_TSTRING: {
      v.kind = Value::Kind::kString;
      std::size_t len = 0;
      const char* s = lua_tolstring(L, idx, &len);  // a string already: no conversion
      v.string.assign(s, len);
      return v;
    }
    case LUA_TTABLE:
      break;
    default:
      throw fail(shown + " must be data (a number, string, boolean or table), got " +
                 luaL_typename(L, idx));
  }

  if (depth > kMaxTableDepth || !lua_checkstack(L, 4)) {
    throw fail(shown + " is nested too deeply (a table that contains itself?)");
  }
  if (lua_getmetatable(L, idx) != 0) {
    lua_pop(L, 1);
    throw fail(shown + " has a metatable; scenario tables must be plain data");
  }
  idx = lua_absindex(L, idx);
  v.kind = Value::Kind::kTable;
  v.table = std::make_shared<Table>();
  std::map<lua_Integer, Value> items;
  lua_pushnil(L);                      // stack: [..., t, ..., nil]
  while (lua_next(L, idx) != 0) {      // stack: [..., key, value]
    if (lua_type(L, -2) == LUA_TSTRING) {
      std::size_t len = 0;
      const char* s = lua_tolstring(L, -2, &len);
      std::string key(s, len);
      Value child = ToValue(L, -1, JoinPath(path, key), origin, depth + 1, file);
      v.table->fields.emplace(std::move(key), std::move(child));
    } else if (lua_type(L, -2) == LUA_TNUMBER && lua_isinteger(L, -2)) {
      const lua_Integer k = lua_tointeger(L, -2);
      Value child = ToValue(L, -1, shown + "[" + std::to_string(k) + "]", origin, depth + 1, file);
      items.emplace(k, std::move(child));
    } else {
      throw fail(shown + " has a key of type " + luaL_typename(L, -2) +
                 "; use names (x = ...) or a list ({a, b, c})");
    }
    lua_pop(L, 1);                     // stack: [..., key]
  }                                    // stack: [..., t, ...]
  if (!items.empty()) {
    if (items.begin()->first != 1 ||
        items.rbegin()->first != static_cast<lua_Integer>(items.size())) {
      throw fail(shown + " is a list with gaps (positions must be 1..n)");
    }
    for (auto& [k, item] : items) v.table->items.push_back(std::move(item));
  }
  return v;
}

// "file.lua:3: msg\nstack traceback:\n\t...\n\t[C]: in ?" -> "scenario file.lua:3: msg ...",
// without the last traceback line (always the C entry point of the protected call).
std::string LuaErrorMessage(const std::string& file, std::string msg) {
  constexpr std::string_view kEntry = "\n\t[C]: in ?";
  if (msg.size() >= kEntry.size() &&
      msg.compare(msg.size() - kEntry.size(), kEntry.size(), kEntry) == 0) {
    msg.resize(msg.size() - kEntry.size());
  }
  // Lua prefixes "file:line:" itself; only when it shortened a long name to "...tail" is
  // the file not at the start, and then it is named once more.
  if (msg.compare(0, file.size() + 1, file + ":") == 0) return "scenario " + msg;
  return "scenario " + file + ": " + msg;
}

}  // namespace

Value EvaluateChunk(std::string_view source, const std::string& file, int origin) {
  const LuaStatePtr state = NewLuaState(kMemoryLimitBytes);
  lua_State* L = state.get();
  lua_pushcfunction(L, OpenScenarioSandbox);
  if (ProtectedCall(L, 0, 1) != LUA_OK) {
    throw std::runtime_error("scenario " + file + ": cannot set up the Lua sandbox: " +
                             ToMessage(L, -1));
  }
  // stack: [env]
  if (LoadText(L, source, "@" + file) != LUA_OK) {  // a syntax error: "file:line: ..."
    throw std::invalid_argument(LuaErrorMessage(file, ToMessage(L, -1)));
  }
  // stack: [env, chunk]
  lua_pushvalue(L, -2);       // stack: [env, chunk, env]
  lua_setupvalue(L, -2, 1);   // the chunk's _ENV; stack: [env, chunk]
  RunLimits limits;
  limits.max_instructions = kMaxInstructions;
  limits.memory_limit_bytes = kMemoryLimitBytes;
  limits.what = "the scenario";
  const int status = RunDataChunk(L, limits, file);  // wall time, memory and signals too
  if (status == LUA_ERRMEM) {  // raised without the message handler: no file:line to give
    throw std::invalid_argument("scenario " + file + ": not enough memory (a scenario may use " +
                                std::to_string(kMemoryLimitBytes >> 20) + " MiB)");
  }
  if (status != LUA_OK) {
    throw std::invalid_argument(LuaErrorMessage(file, ToMessage(L, -1)));
  }
  // stack: [env, result]
  if (lua_type(L, -1) != LUA_TTABLE) {
    throw std::invalid_argument("scenario " + file + ": must return a table, got " +
                                luaL_typename(L, -1) + " (end the file with return { ... })");
  }
  return ToValue(L, -1, "", origin, 0, file);
}

std::string ReadFile(const std::string& path) {
  return util::ReadInputFile(path, util::input::kScenario);  // issue 26: the one reader
}

std::string FormatNumber(double v) {
  std::array<char, 64> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), result.ptr);
}

std::string Clip(std::string_view s) {
  // issue 26: control characters and NUL escaped (a NUL would end the message in what())
  if (s.size() <= kMaxEchoed) return util::EscapeText(s);
  return util::EscapeText(s.substr(0, kMaxEchoed)) + "... (" + std::to_string(s.size()) + " bytes)";
}

std::string Quote(std::string_view s) { return "\"" + Clip(s) + "\""; }

std::string JoinPath(const std::string& parent, std::string_view key) {
  return parent.empty() ? Clip(key) : parent + "." + Clip(key);
}

// "string \"4d\"", "number 3", "boolean true", "table": what a message says it got.
std::string Describe(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kBoolean: return v.boolean ? "boolean true" : "boolean false";
    case Value::Kind::kNumber: return "number " + FormatNumber(v.number);
    case Value::Kind::kString: return "string " + Quote(v.string);
    case Value::Kind::kTable: return v.table->items.empty() ? "table" : "a list";
  }
  return "?";
}

}  // namespace tiltops::scripting::scenario
