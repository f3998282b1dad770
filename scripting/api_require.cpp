// The procedure API: libraries (require) and the test header (test).
#include "scripting/api_support.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "scripting/scenario_loader.hpp"
#include "util/echo_value.hpp"
#include "util/input_file.hpp"

namespace tiltops::scripting {

namespace {

// require(name): procedures/lib/<name>.lua ("a.b" -> lib/a/b.lua), run once per session
// in its own strict _ENV; the result (true if none) is cached.
int L_require(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  EngineState* e = EngineOf(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, e->loaded_ref);  // stack: [name, loaded]
  const int loaded = lua_gettop(L);
  const int cached = lua_getfield(L, loaded, name);  // stack: [name, loaded, value]
  if (cached == LUA_TBOOLEAN && !lua_toboolean(L, -1)) return luaL_error(L, "require: '%s' requires itself (a cycle)", name);
  if (cached != LUA_TNIL) return 1;
  lua_pop(L, 1);
  char path[1024] = {0};
  char chunkname[1100] = {0};
  int status = LUA_OK;
  ErrorText err;
  {
    try {
      const std::string n = name;
      const bool ok = !n.empty() && n.front() != '.' && n.back() != '.' && n.find("..") == std::string::npos &&
                      std::all_of(n.begin(), n.end(), [](char c) {
                        return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
                               c == '_' || c == '.';
                      });
      if (!ok) throw std::invalid_argument(util::EchoValue(n) + " is not a library name (lower case, digits, _ and . only)");
      std::string rel = n;
      std::replace(rel.begin(), rel.end(), '.', '/');
      const std::string dir = e->options.lib_dir.empty() ? ProceduresDir() + "/lib" : e->options.lib_dir;
      const std::string file = dir + "/" + rel + ".lua";
      std::error_code ec;
      if (!std::filesystem::exists(file, ec)) throw std::invalid_argument("no library " + util::EchoValue(n) + " (looked for " + file + ")");
      const std::string source = util::ReadInputFile(file, util::input::kProcedureLibrary);  // issue 26
      std::snprintf(path, sizeof path, "%s", file.c_str());
      std::snprintf(chunkname, sizeof chunkname, "@%s", file.c_str());
      status = LoadText(L, source, chunkname);  // protected: pushes the chunk or the message
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "require: %s", err.text);
  if (status != LUA_OK) return lua_error(L);  // "file:line: syntax error"
  // stack: [name, loaded, chunk]
  lua_pushboolean(L, 0);
  lua_setfield(L, loaded, name);  // loading (a cycle is an error)
  PushProcedureEnv(L);             // stack: [name, loaded, chunk, env]
  lua_setupvalue(L, -2, 1);        // stack: [name, loaded, chunk]
  lua_pushvalue(L, 1);
  lua_call(L, 1, 1);               // stack: [name, loaded, result]
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushboolean(L, 1);
  }
  lua_pushvalue(L, -1);
  lua_setfield(L, loaded, name);   // stack: [name, loaded, result]
  return 1;
}

int L_test(lua_State* /*L*/) { return 0; }  // the test header: read by `tiltops test`

const ApiFunction kRequireGlobals[] = {
    {"require", L_require, "(name)",
     "`procedures/lib/NAME.lua` (`a.b` is `lib/a/b.lua`), run once per session in its own strict environment; "
     "returns its result (true if none)."},
    {"test", L_test, "{...}", "A test header, read by `tiltops test` (procedures/README.md); does nothing in a run."},
};

}  // namespace

const ApiLibrary& RequireGlobals() {
  static const ApiLibrary lib{nullptr, kRequireGlobals, "Libraries and tests", ""};
  return lib;
}

}  // namespace tiltops::scripting
