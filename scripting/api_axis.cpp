// The procedure API: axis ownership (issue 29). A recovery procedure running beside the
// daily plan takes the axis it works on:
//   axis.claim(name)    -> true, or nil and the refusal naming the holder (another
//                          procedure, or the operator's hold). While it holds the axis the
//                          plan's and the ground loop's automatic commands on it are
//                          cancelled when due ("suspended: pivot claimed by procedure X");
//                          its own commands and the operator's go.
//   axis.release(name)  -> true, or false when it did not hold it.
//   axis.holder(name)   -> the holding procedure's name, or nil.
// The engine gives every axis a procedure holds back when it ends: finished, failed or
// aborted (EngineState::Stop).
#include "scripting/api_support.hpp"

#include <algorithm>

#include "control/session.hpp"

namespace tiltops::scripting {
namespace {

control::Axis AxisArg(lua_State* L, const char* what) {
  const char* name = luaL_checkstring(L, 1);
  const std::optional<control::Axis> a = control::ParseAxis(name);
  if (!a) luaL_error(L, "%s: unknown axis '%s' (pivot, pitch or torquer)", what, name);
  return *a;
}

int L_axis_claim(lua_State* L) {
  const control::Axis a = AxisArg(L, "axis.claim");
  EngineState* e = EngineOf(L);
  ErrorText err, refusal;  // fixed buffers: nothing to destroy when luaL_error jumps
  {
    try {
      const std::string why = e->session.ClaimAxis(a, e->name);
      if (why.empty() && std::find(e->claims.begin(), e->claims.end(), a) == e->claims.end()) e->claims.push_back(a);
      if (!why.empty()) {
        e->Log("axis.claim refused: " + why);
        refusal.Set(why.c_str());
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "axis.claim: %s", err.text);
  if (!refusal.set) {
    lua_pushboolean(L, 1);
    return 1;
  }
  lua_pushnil(L);
  lua_pushstring(L, refusal.text);
  return 2;
}

int L_axis_release(lua_State* L) {
  const control::Axis a = AxisArg(L, "axis.release");
  EngineState* e = EngineOf(L);
  ErrorText err;
  bool released = false;
  {
    try {
      released = e->session.ReleaseAxisClaim(a, e->name, "released by " + e->name);
      std::erase(e->claims, a);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "axis.release: %s", err.text);
  lua_pushboolean(L, released ? 1 : 0);
  return 1;
}

int L_axis_holder(lua_State* L) {
  const control::Axis a = AxisArg(L, "axis.holder");
  const std::string& holder = EngineOf(L)->session.axis_claimant(a);
  if (holder.empty()) {
    lua_pushnil(L);
  } else {
    lua_pushlstring(L, holder.data(), holder.size());
  }
  return 1;
}

const ApiFunction kAxis[] = {
    {"claim", L_axis_claim, "(name)",
     "Take the axis `\"pivot\"`, `\"pitch\"` or `\"torquer\"`: true, or nil and the refusal naming the holder "
     "(another procedure, or the operator's hold). While held, the plan's and the ground loop's automatic "
     "commands on it are cancelled when due (\"suspended: pivot claimed by procedure X\"); the holder's own "
     "commands and the operator's go. Given back when the procedure ends (finished, failed or aborted)."},
    {"release", L_axis_release, "(name)", "Give the axis back: true, or false when this procedure did not hold it."},
    {"holder", L_axis_holder, "(name)", "The name of the procedure holding the axis, or nil."},
};

}  // namespace

const ApiLibrary& AxisLibrary() {
  static const ApiLibrary lib{"axis", kAxis, "Axis ownership",
                              "A recovery procedure running beside the daily plan takes the axis it works on "
                              "(issue 29): a second claim on a held axis is refused with the holder named."};
  return lib;
}

}  // namespace tiltops::scripting
