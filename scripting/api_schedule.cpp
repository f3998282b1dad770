// The procedure API: the command schedule (schedule.*; procedures/README.md).
#include "scripting/api_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "control/operator_language.hpp"
#include "control/session.hpp"

namespace tiltops::scripting {

using control::CommandKind;
using control::CommandSource;
using control::CommandState;

namespace {

// schedule.at(t, "pivot_pair", {...}): a plan's command (source "plan").
int L_schedule_at(lua_State* L) {
  const double t = TimeArg(L, 1, "schedule.at");
  const char* name = luaL_checkstring(L, 2);
  const CommandSpec* spec = FindCommandSpec(name);
  if (spec == nullptr) {
    return luaL_error(L, "schedule.at: unknown command '%s' (pivot_pair, pivot_step, torquer, pitch_bias)", name);
  }
  char what[64];
  std::snprintf(what, sizeof what, "schedule.at %s", spec->name);
  if (ArgIndex(*spec, "at") >= 0 && lua_istable(L, 3)) {
    lua_getfield(L, 3, "at");
    if (!lua_isnil(L, -1)) return luaL_error(L, "%s: the time is the first argument; 'at' is not allowed here", what);
    lua_pop(L, 1);
  }
  return SubmitCommand(L, *spec, 3, CommandSource::kPlan, t, what);
}

// schedule.list{kind=, source=, state=, origin=, open=, from=, to=} -> handles by time.
int L_schedule_list(lua_State* L) {
  EngineState* e = EngineOf(L);
  const char* kind = nullptr;
  const char* source = nullptr;
  const char* state = nullptr;
  const char* origin = nullptr;
  int open = -1;
  double from = -HUGE_VAL, to = HUGE_VAL;
  if (!lua_isnoneornil(L, 1)) {
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_pushnil(L);
    while (lua_next(L, 1) != 0) {
      const char* key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
      static const char* const kKeys[] = {"kind", "source", "state", "origin", "open", "from", "to"};
      if (std::none_of(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return std::strcmp(k, key) == 0; })) {
        return luaL_error(L, "schedule.list: unknown filter '%s' (kind, source, state, origin, open, from, to)", key);
      }
      lua_pop(L, 1);
    }
    if (lua_getfield(L, 1, "kind") != LUA_TNIL) kind = luaL_checkstring(L, -1);
    if (lua_getfield(L, 1, "source") != LUA_TNIL) source = luaL_checkstring(L, -1);
    if (lua_getfield(L, 1, "state") != LUA_TNIL) state = luaL_checkstring(L, -1);
    if (lua_getfield(L, 1, "origin") != LUA_TNIL) origin = luaL_checkstring(L, -1);
    if (lua_getfield(L, 1, "open") != LUA_TNIL) open = lua_toboolean(L, -1);
    if (lua_getfield(L, 1, "from") != LUA_TNIL) from = TimeArg(L, lua_gettop(L), "schedule.list from");
    if (lua_getfield(L, 1, "to") != LUA_TNIL) to = TimeArg(L, lua_gettop(L), "schedule.list to");
    if (kind != nullptr && !control::ParseCommandKind(kind)) return luaL_error(L, "schedule.list: unknown kind '%s'", kind);
  }
  const auto& all = e->session.queue().retained();
  // Ids in time order (ties by id). The vector is the only C++ object alive while the
  // handles are pushed; those pushes can fail only when Lua is out of memory.
  std::vector<int> ids;
  for (const control::Command& c : all) {
    const std::string_view k = control::ToString(c.kind);
    if (kind == nullptr ? c.kind == CommandKind::kPitchReference : k != kind) continue;
    if (source != nullptr && control::ToString(c.source) != source) continue;
    if (state != nullptr && control::ToString(c.state) != state) continue;
    if (origin != nullptr && c.origin != origin) continue;
    if (open >= 0 && c.is_open() != (open == 1)) continue;
    if (c.t_tag < from || c.t_tag > to) continue;
    ids.push_back(c.id);
  }
  std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) { return all[static_cast<size_t>(a - 1)].t_tag < all[static_cast<size_t>(b - 1)].t_tag; });
  lua_createtable(L, static_cast<int>(ids.size()), 0);
  lua_Integer n = 0;
  for (int id : ids) {
    PushCommand(L, id);
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}

int L_schedule_get(lua_State* L) {
  const int id = static_cast<int>(luaL_checkinteger(L, 1));
  if (EngineOf(L)->session.queue().Find(id) == nullptr) {
    lua_pushnil(L);
  } else {
    PushCommand(L, id);
  }
  return 1;
}

int L_schedule_state(lua_State* L) {
  const int id = CommandIdArg(L, 1, "schedule.state");
  const control::Command* c = EngineOf(L)->session.queue().Find(id);
  if (c == nullptr) return luaL_error(L, "schedule.state: no command #%d", id);
  PushView(L, control::ToString(c->state));
  PushView(L, c->reason);
  return 2;
}

int L_schedule_cancel(lua_State* L) { return CancelCommand(L, CommandIdArg(L, 1, "schedule.cancel"), 2); }

int L_schedule_next(lua_State* L) {
  const char* kind = luaL_optstring(L, 1, nullptr);
  for (const control::Command* c : EngineOf(L)->session.queue().Upcoming()) {
    if (kind == nullptr ? c->kind == CommandKind::kPitchReference : control::ToString(c->kind) != kind) continue;
    PushCommand(L, c->id);
    return 1;
  }
  lua_pushnil(L);
  return 1;
}


const ApiFunction kSchedule[] = {
    {"at", L_schedule_at, "(t, command, args)",
     "A plan command (source `plan`) at time or time tag `t`: `command` is a `cmd.*` command name "
     "(`\"pivot_pair\"`, ...), `args` its table without `at`. Returns a handle (as `cmd.*`)."},
    {"list", L_schedule_list, "([{kind, source, state, origin, open, from, to}])",
     "Handles in time order, filtered (routine pitch-reference updates only with `kind = \"pitch_ref\"`)."},
    {"get", L_schedule_get, "(id)", "The handle of command `id`, or nil."},
    {"state", L_schedule_state, "(id or handle)", "`state, reason` of the command."},
    {"cancel", L_schedule_cancel, "(id or handle [, why])", "`true, message` or `nil, message`."},
    {"next", L_schedule_next, "([kind])", "The soonest open command (not a pitch-reference update), or nil."},
};

}  // namespace

const ApiLibrary& ScheduleLibrary() {
  static const ApiLibrary lib{"schedule", kSchedule, "The schedule", ""};
  return lib;
}

}  // namespace tiltops::scripting
