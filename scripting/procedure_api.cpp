// The procedure API: opens the libraries of the binding files (api_*.cpp, one per library,
// each with its table of ApiFunctions) into the API table, runs the prelude, and makes
// everything read-only and the globals strict. What `tiltops check` knows of the API
// (ApiTables, ApiGlobals) and what `tiltops help api` prints (api_docs.cpp) are read from the
// same tables.
#include "scripting/procedure_api.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "control/session.hpp"
#include "scripting/api_support.hpp"
#include "scripting/sandbox.hpp"

namespace tiltops::scripting {
namespace {

// The standard functions and libraries a procedure may use (no load, dofile,
// collectgarbage, ...). The libraries become read-only proxies.
constexpr ApiField kBaseNames[] = {
    {"assert", "(v [, message])"},  {"error", "(message [, level])"}, {"ipairs", "(t)"},
    {"next", "(t [, k])"},          {"pairs", "(t)"},                 {"rawequal", "(a, b)"},
    {"rawget", "(t, k)"},           {"rawlen", "(v)"},                {"rawset", "(t, k, v)"},
    {"select", "(n, ...)"},         {"setmetatable", "(t, mt)"},      {"getmetatable", "(v)"},
    {"tonumber", "(v [, base])"},   {"tostring", "(v)"},              {"type", "(v)"},
    {"_VERSION", ""}};
constexpr ApiField kStandardLibraries[] = {
    {"string", "Lua's string library, read-only. A pattern whose backtracking could take more than 1e9 steps "
               "on its subject is refused before it runs (`plain` finds are always allowed)."},
    {"table", "Lua's table library, read-only."},
    {"math", "Lua's math library, read-only; `math.random` is seeded from the scenario's seed."},
    {"utf8", "Lua's utf8 library, read-only."}};

// Every library of the API, in the order they are opened (and documented).
const std::vector<const ApiLibrary*>& Libraries() {
  static const std::vector<const ApiLibrary*> libs = {
      &TimeGlobals(),   &OrbitLibrary(),    &PivotLibrary(),    &TlmLibrary(),    &TlmGlobals(),
      &CmdLibrary(),    &CommandGlobals(),  &ScheduleLibrary(), &WaitGlobals(),   &CheckGlobals(),
      &PromptGlobals(), &WatchdogLibrary(), &OutputLibrary(),   &RequireGlobals(), &StatusLibrary(),
      &EkfLibrary(),    &DetectionLibrary(), &AxisLibrary()};
  return libs;
}

// The undefined-name handler of the API's strict globals: (api, key) -> the message.
int UndefinedGlobal(lua_State* L) {
  if (lua_type(L, 2) != LUA_TSTRING) {
    lua_pushfstring(L, "undefined global (a %s key)", luaL_typename(L, 2));
    return 1;
  }
  const char* key = lua_tostring(L, 2);
  char hint[400];
  std::snprintf(hint, sizeof hint, "%s", ForbiddenHint(key).c_str());  // the string dies here
  if (hint[0] != '\0') {
    lua_pushfstring(L, "'%s' is not available in a procedure (sandbox): %s", key, hint);
  } else {
    lua_pushfstring(L, "undefined global '%s'", key);
  }
  return 1;
}

// A limit of a resume tripped: the stop is sticky (a pcall cannot keep the procedure going).
// A signal aborts the procedure (the run ends interrupted); a limit is its error.
void OnLimitExceeded(void* ctx, const std::string& message) {
  auto* e = static_cast<EngineState*>(ctx);
  if (e->fatal.empty()) {
    e->fatal = message;
    e->stop_kind = e->limits.interrupted != 0 ? StopKind::kAborted : StopKind::kError;
  }
}

// stack: [..., api] -> opens lib into api (a read-only table, or globals).
void OpenLibrary(lua_State* L, int api, const ApiLibrary& lib) {
  if (lib.name == nullptr) {
    for (const ApiFunction& f : lib.functions) {
      lua_pushcfunction(L, f.fn);
      lua_setfield(L, api, f.name);
    }
    return;
  }
  lua_createtable(L, 0, static_cast<int>(lib.functions.size()));
  for (const ApiFunction& f : lib.functions) {
    lua_pushcfunction(L, f.fn);
    lua_setfield(L, -2, f.name);
  }                                    // stack: [..., t]
  MakeReadOnly(L, lib.name, lib.call); // stack: [..., proxy]
  lua_setfield(L, api, lib.name);
}

// The names the prelude adds to the API and the docs it returns: read by running it over an
// empty table.
struct PreludeRead {
  std::vector<std::string> names;
  std::vector<PreludeDoc> docs;
};
PreludeRead ReadPrelude() {
  const LuaStatePtr state = NewLuaState(std::size_t{16} << 20);
  lua_State* L = state.get();
  OpenSandboxLibs(L);
  lua_newtable(L);  // stack: [api]
  lua_pushcfunction(L, [](lua_State* Ls) { return RunPrelude(Ls, 1, /*keep_docs=*/true); });
  lua_pushvalue(L, 1);  // stack: [api, f, api]
  if (ProtectedCall(L, 1, 1) != LUA_OK) {
    throw std::logic_error("procedure prelude: " + ToMessage(L, -1));
  }
  PreludeRead out;       // stack: [api, docs]
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {  // stack: [api, docs, key, value]
    if (lua_type(L, -2) == LUA_TSTRING) out.names.emplace_back(lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  std::sort(out.names.begin(), out.names.end());
  const auto n = static_cast<lua_Integer>(luaL_len(L, 2));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_geti(L, 2, i);  // stack: [api, docs, entry]
    PreludeDoc d;
    for (auto [key, field] : {std::pair{"name", &d.name}, std::pair{"args", &d.args}, std::pair{"doc", &d.doc}}) {
      lua_getfield(L, -1, key);
      if (const char* v = lua_tostring(L, -1)) *field = v;
      lua_pop(L, 1);
    }
    out.docs.push_back(std::move(d));
    lua_pop(L, 1);
  }
  return out;
}

const PreludeRead& Prelude() {
  static const PreludeRead read = ReadPrelude();
  return read;
}

}  // namespace

// --------------------------------------------------------------------------- the limits

void EngineState::ArmInstructionBudget(lua_State* thread) {
  limits.max_instructions = options.instruction_limit;
  limits.max_wall_s = options.wall_limit_s;
  limits.memory_is_fatal = true;
  limits.memory_limit_bytes = options.memory_limit_bytes;
  limits.what = "procedure";
  limits.suffix = " without waiting";
  limits.skip_chunk = kPreludeName;
  limits.on_exceeded = OnLimitExceeded;
  limits.ctx = this;
  const double t = session.time();
  const bool fresh = !(t == budget_t);  // one budget per simulated instant
  budget_t = t;
  ArmLimits(thread, &limits, fresh);
}

void EngineState::CountCreated(Created kind) {
  const double t = session.time();
  // "at most N" (and, past the first day, how the limit grew), for the message.
  const auto limit_text = [t](const CreationLimit& l) {
    const auto n = static_cast<long long>(l.At(t));
    std::string s = "at most " + std::to_string(n);
    if (t >= 86400.0) s += " (" + std::to_string(static_cast<long long>(l.base)) + " + " +
                           std::to_string(static_cast<long long>(l.per_day)) + " per simulated day)";
    return s;
  };
  const auto refuse = [](const std::string& what) {
    throw std::length_error(what + " (the limit of one procedure run: a loop?)");
  };
  switch (kind) {
    case Created::kCommand: {
      if (static_cast<double>(commands_submitted) >= kCommandsPerRun.At(t)) {
        refuse("the procedure has submitted " + std::to_string(commands_submitted) + " commands, " +
               limit_text(kCommandsPerRun));
      }
      int open = 0;
      for (const int id : session.queue().open_ids()) {
        const control::Command* c = session.queue().Find(id);
        if (c != nullptr && c->origin == name &&
            (c->source == control::CommandSource::kProcedure || c->source == control::CommandSource::kPlan)) {
          ++open;
        }
      }
      if (open >= kMaxPendingCommands) {
        refuse("the procedure has " + std::to_string(open) + " commands pending, at most " +
               std::to_string(kMaxPendingCommands) + " at once");
      }
      ++commands_submitted;
      break;
    }
    case Created::kEvent:
      if (static_cast<double>(events_created) >= kEventsPerRun.At(t)) {
        refuse("the procedure has logged " + std::to_string(events_created) + " events (log lines, checks, steps, "
               "prompts, watchdogs), " + limit_text(kEventsPerRun));
      }
      ++events_created;
      break;
    case Created::kStep:
      if (static_cast<double>(steps.size()) >= kStepsPerRun.At(t)) {
        refuse("the procedure has " + std::to_string(steps.size()) + " steps of different names, " +
               limit_text(kStepsPerRun));
      }
      break;
    case Created::kOutputFile:
      if (static_cast<double>(output_files.size()) >= kOutputFilesPerRun.At(t)) {
        refuse("the procedure has written " + std::to_string(output_files.size()) + " files, " +
               limit_text(kOutputFilesPerRun));
      }
      break;
  }
}

// --------------------------------------------------------------------------- building the API

void PushProcedureEnv(lua_State* L) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, EngineOf(L)->api_ref);  // stack: [api]
  PushStrictEnv(L, -1, /*guard_globals=*/true);             // stack: [api, env]
  lua_remove(L, -2);                                         // stack: [env]
}

int OpenProcedureApi(lua_State* L) {
  auto* e = static_cast<EngineState*>(lua_touserdata(L, 1));
  SetEngineOf(L, e);

  // Deterministic math.random: seeded from the scenario (Lua seeds it from the clock).
  lua_getglobal(L, "math");
  lua_getfield(L, -1, "randomseed");
  lua_pushinteger(L, static_cast<lua_Integer>(e->session.scenario().seed & 0x7fffffffffffffffULL));
  lua_call(L, 1, 0);
  lua_pop(L, 1);
  // Strings' metatable is shared by every procedure: keep it out of reach.
  lua_pushliteral(L, "");
  lua_getmetatable(L, -1);                  // stack: [..., "", mt]
  lua_pushliteral(L, "string");
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 2);

  RegisterCommandMeta(L);

  // Channel name -> index.
  lua_createtable(L, 0, control::kChannelCount);
  for (int i = 0; i < control::kChannelCount; ++i) {
    const control::ChannelInfo& info = control::InfoOf(static_cast<control::Channel>(i));
    lua_pushlstring(L, info.name.data(), info.name.size());
    lua_pushinteger(L, i);
    lua_rawset(L, -3);
  }
  e->channels_ref = luaL_ref(L, LUA_REGISTRYINDEX);

  lua_newtable(L);
  e->loaded_ref = luaL_ref(L, LUA_REGISTRYINDEX);

  lua_newtable(L);  // stack: [api]
  const int api = lua_gettop(L);
  for (const ApiField& base : kBaseNames) {
    lua_getglobal(L, base.name);
    lua_setfield(L, api, base.name);
  }
  for (const ApiField& lib : kStandardLibraries) {
    lua_getglobal(L, lib.name);
    MakeReadOnly(L, lib.name);
    lua_setfield(L, api, lib.name);
  }
  for (const ApiLibrary* lib : Libraries()) OpenLibrary(L, api, *lib);
  BuildScenarioTable(L, e->session);

  RunPrelude(L, api);  // step, precondition, wait_check, the pcall wrappers
  // api.coroutine was set by the prelude; make it read-only too.
  lua_getfield(L, api, "coroutine");
  MakeReadOnly(L, "coroutine");
  lua_setfield(L, api, "coroutine");

  // Reading a name the API does not have is an error (strict globals).
  MakeStrictGlobals(L, api, UndefinedGlobal, "procedure API");
  lua_pushvalue(L, api);
  e->api_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_settop(L, 0);
  return 0;
}

// --------------------------------------------------------------------------- what check knows

const std::vector<ApiTable>& ApiTables() {
  static const std::vector<ApiTable> tables = [] {
    std::vector<ApiTable> out;
    for (const ApiLibrary* lib : Libraries()) {
      if (lib->name == nullptr) continue;
      ApiTable t{lib->name, {}};
      for (const ApiFunction& f : lib->functions) t.members.emplace_back(f.name);
      out.push_back(std::move(t));
    }
    return out;
  }();
  return tables;
}

const std::vector<std::string>& ApiGlobals() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ApiField& f : kBaseNames) out.emplace_back(f.name);
    for (const ApiField& f : kStandardLibraries) out.emplace_back(f.name);
    for (const ApiLibrary* lib : Libraries()) {
      if (lib->name != nullptr) {
        out.emplace_back(lib->name);
        continue;
      }
      for (const ApiFunction& f : lib->functions) out.emplace_back(f.name);
    }
    for (const std::string& n : Prelude().names) out.push_back(n);
    out.emplace_back("scenario");
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }();
  return names;
}

// --------------------------------------------------------------------------- what help prints

const std::vector<const ApiLibrary*>& ApiLibraries() { return Libraries(); }
std::span<const ApiField> BaseFunctions() { return kBaseNames; }
std::span<const ApiField> StandardLibraries() { return kStandardLibraries; }
const std::vector<PreludeDoc>& PreludeDocs() { return Prelude().docs; }

const std::vector<std::string>& ForbiddenGlobals() {
  static const std::vector<std::string> names = {"os", "io", "package", "debug", "dofile", "loadfile", "load",
                                                 "loadstring", "collectgarbage", "_G"};
  return names;
}

std::string ForbiddenHint(std::string_view name) {
  if (name == "os") return "no processes, clocks or environment; use now(), utc(), fmt_time() for time";
  if (name == "io") return "no files; use log() to report and output.write(name, text) for a file in the run folder";
  if (name == "package" || name == "dofile" || name == "loadfile") return "use require(\"name\") for procedures/lib/name.lua";
  if (name == "debug") return "use log() and the traceback of an error";
  if (name == "load" || name == "loadstring") return "procedures do not compile code at run time";
  if (name == "collectgarbage") return "memory is managed by the session";
  if (name == "_G") return "globals live in the procedure's own environment";
  return {};
}

}  // namespace tiltops::scripting
