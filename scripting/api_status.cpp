// The procedure API: the session's status (status.*).
#include "scripting/api_support.hpp"

#include <cmath>

#include "control/session.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {

namespace {

int L_status_torquer_auto(lua_State* L) {
  lua_pushboolean(L, EngineOf(L)->session.torquer_auto());
  return 1;
}
int L_status_pivot_schedule(lua_State* L) {
  lua_pushstring(L, EngineOf(L)->session.pivot_autoschedule() ? "auto" : "off");
  return 1;
}
int L_status_pivot_projected(lua_State* L) {
  lua_pushnumber(L, deg(EngineOf(L)->session.ProjectedPivot()));
  return 1;
}
int L_status_torquer_polarity(lua_State* L) {
  lua_pushinteger(L, EngineOf(L)->session.commanded_polarity());
  return 1;
}
int L_status_pitch_bias(lua_State* L) {
  lua_pushnumber(L, deg(EngineOf(L)->session.pitch_bias_rad()));
  return 1;
}
int L_status_alarms(lua_State* L) {
  const auto& alarms = EngineOf(L)->session.alarms();
  lua_createtable(L, static_cast<int>(alarms.size()), 0);
  lua_Integer n = 0;
  for (const control::Alarm& a : alarms) {
    lua_createtable(L, 0, 6);
    SetString(L, "key", a.key);
    SetString(L, "procedure", a.procedure);  // the suggested recovery procedure (issue 11)
    SetString(L, "text", a.text);
    SetNumber(L, "t_s", a.t_raised);
    SetBool(L, "active", a.active);
    SetBool(L, "acknowledged", a.acknowledged);
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}
int L_status_operator_inputs(lua_State* L) {
  const double since = lua_isnoneornil(L, 1) ? -HUGE_VAL : TimeArg(L, 1, "status.operator_inputs");
  lua_newtable(L);
  lua_Integer n = 0;
  for (const auto& [t, line] : EngineOf(L)->session.operator_inputs()) {
    if (t < since) continue;
    lua_createtable(L, 0, 2);
    SetNumber(L, "t_s", t);
    SetString(L, "line", line);
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}
int L_status_procedure(lua_State* L) {
  EngineState* e = EngineOf(L);
  lua_createtable(L, 0, 4);
  SetString(L, "name", e->name);
  SetString(L, "path", e->path);
  SetString(L, "state", ToString(e->state));
  SetString(L, "step", e->current_step);
  return 1;
}


const ApiFunction kStatus[] = {
    {"held", HeldStatus, "(axis)", "Whether `axis` is held (as `held`)."},
    {"torquer_auto", L_status_torquer_auto, "()", "Whether the Eq. 32 torquer logic is automatic."},
    {"pivot_schedule", L_status_pivot_schedule, "()", "Whether the ground loop schedules its own pivot pairs."},
    {"pivot_projected_deg", L_status_pivot_projected, "()", "The pivot angle once every open pivot command is executed, deg."},
    {"torquer_polarity", L_status_torquer_polarity, "()", "The commanded torquer polarity (-1, 0, +1)."},
    {"pitch_bias_deg", L_status_pitch_bias, "()", "The pitch reference's bias, deg."},
    {"alarms", L_status_alarms, "()",
     "`{key, text, t_s, active, acknowledged, procedure}` per alarm (`procedure`: the recovery procedure it "
     "suggests, or empty)."},
    {"operator_inputs", L_status_operator_inputs, "([since])", "`{t_s, line}` per operator input: a procedure sees the overrides."},
    {"procedure", L_status_procedure, "()", "`{name, path, state, step}` of the running procedure."},
};

}  // namespace

const ApiLibrary& StatusLibrary() {
  static const ApiLibrary lib{"status", kStatus, "The session's status", ""};
  return lib;
}

}  // namespace tiltops::scripting
