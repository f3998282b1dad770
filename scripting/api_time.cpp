// The procedure API: time, orbit and the attitude reference (procedures/README.md).
#include "scripting/api_support.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <cstring>
#include <ctime>

#include <filesystem>

#include "control/orbit_knowledge.hpp"
#include "control/pivot_control.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {

namespace {

int L_now(lua_State* L) {
  lua_pushnumber(L, EngineOf(L)->session.time());
  return 1;
}

int L_run_end(lua_State* L) {
  const double t = EngineOf(L)->options.run_end_s;
  if (std::isfinite(t)) {
    lua_pushnumber(L, t);
  } else {
    lua_pushnil(L);
  }
  return 1;
}

int L_utc(lua_State* L) {
  EngineState* e = EngineOf(L);
  const double t = OptTime(L, 1, "utc");
  const double unix_s = e->session.scenario().orbit.epoch_unix_s + t;
  const std::time_t whole = static_cast<std::time_t>(std::floor(unix_s));
  std::tm tm{};
  gmtime_r(&whole, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  lua_pushstring(L, buf);
  return 1;
}

int L_fmt_time(lua_State* L) {
  const double t = OptTime(L, 1, "fmt_time");
  const double a = std::abs(t);
  const long total = static_cast<long>(std::floor(a + 1e-6));
  const long d = total / 86400, h = (total % 86400) / 3600, m = (total % 3600) / 60, s = total % 60;
  std::string buf;
  if (d > 0) {
    buf = fmt::format("{}{}d{:02}:{:02}:{:02}", t < 0 ? "-" : "", d, h, m, s);
  } else {
    buf = fmt::format("{}{:02}:{:02}:{:02}", t < 0 ? "-" : "", h, m, s);
  }
  lua_pushlstring(L, buf.data(), buf.size());
  return 1;
}

int L_time_since_node(lua_State* L) {
  const double t = OptTime(L, 1, "time_since_node");
  lua_pushnumber(L, EngineOf(L)->session.reference().TimeSinceNode(t));
  return 1;
}

int L_next_ascending_node(lua_State* L) {
  const double t = OptTime(L, 1, "orbit.next_ascending_node");
  lua_pushnumber(L, EngineOf(L)->session.reference().NextAscendingNode(t));
  return 1;
}

int L_next_descending_node(lua_State* L) {
  const double t = OptTime(L, 1, "orbit.next_descending_node");
  lua_pushnumber(L, EngineOf(L)->session.reference().NextDescendingNode(t));
  return 1;
}

// orbit.update(path): replace the ground's orbit knowledge from a CCSDS OPM (issue 13). A
// relative path is looked up in the working directory, then in the procedures folder.
int L_orbit_update(lua_State* L) {
  const char* path = luaL_checkstring(L, 1);
  EngineState* e = EngineOf(L);
  ErrorText err, result;  // fixed buffers: nothing with a destructor lives past the scope
  {
    try {
      std::string p = path;
      if (std::filesystem::path(p).is_relative() && !std::filesystem::exists(p) &&
          std::filesystem::exists(std::filesystem::path(ProceduresDir()) / p)) {
        p = (std::filesystem::path(ProceduresDir()) / p).string();
      }
      result.Set(control::UpdateOrbitKnowledgeFromOpmFile(e->session, p, "procedure").c_str());
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "orbit.update: %s", err.text);
  lua_pushstring(L, result.text);
  return 1;
}

int L_orbit_elements(lua_State* L) {
  const double t = OptTime(L, 1, "orbit.elements");
  const sim::OrbitElements el = EngineOf(L)->session.reference().ElementsAt(t);
  lua_createtable(L, 0, 8);
  SetNumber(L, "t_s", t);
  SetNumber(L, "a_km", el.a_m / 1000.0);
  SetNumber(L, "e", el.e);
  SetNumber(L, "i_deg", deg(el.i_rad));
  SetNumber(L, "raan_deg", deg(el.raan_rad));
  SetNumber(L, "argp_deg", deg(el.argp_rad));
  SetNumber(L, "nu_deg", deg(el.nu_rad));
  SetString(L, "knowledge", EngineOf(L)->session.orbit_knowledge_id());  // issue 13: K<n> source epoch
  return 1;
}

int L_ref(lua_State* L) {
  const double t = OptTime(L, 1, "ref");
  const control::ReferenceSample r = EngineOf(L)->session.reference().At(t);
  lua_createtable(L, 0, 14);
  SetNumber(L, "t_s", t);
  SetNumber(L, "t_node_s", r.t_node_s);
  SetNumber(L, "roll_deg", deg(r.paper.roll_rad));
  SetNumber(L, "pitch_deg", deg(r.paper.pitch_rad));
  SetNumber(L, "yaw_deg", deg(r.paper.yaw_rad));
  SetNumber(L, "roll_rate_deg_s", deg(r.paper_rate.roll_rad));
  SetNumber(L, "pitch_rate_deg_s", deg(r.paper_rate.pitch_rad));
  SetNumber(L, "yaw_rate_deg_s", deg(r.paper_rate.yaw_rad));
  SetNumber(L, "roll_geo_deg", deg(r.geometric.roll_rad));
  SetNumber(L, "pitch_geo_deg", deg(r.geometric.pitch_rad));
  SetNumber(L, "yaw_geo_deg", deg(r.geometric.yaw_rad));
  SetNumber(L, "dlat_deg", deg(r.dlat_rad));
  SetNumber(L, "dlon_deg", deg(r.dlon_rad));
  // γ* = ψ̇_ref/ω0 − φ_ref: the pivot that holds the roll on its reference with the
  // momentum on the Earth's axis (control/pivot_control.hpp).
  SetNumber(L, "pivot_deg", deg(EngineOf(L)->session.pivot_controller().IdealPivot(t, EngineOf(L)->session.reference())));
  return 1;
}

// pivot.ideal_deg([t]): γ*(t), deg.
int L_pivot_ideal(lua_State* L) {
  const double t = OptTime(L, 1, "pivot.ideal_deg");
  const control::Session& s = EngineOf(L)->session;
  lua_pushnumber(L, deg(s.pivot_controller().IdealPivot(t, s.reference())));
  return 1;
}

// pivot.predict{t = ..., interval_s = scenario's, tau_s = scenario's}: the open-loop
// prediction of the pair at t (PivotController::Predict): it moves the pivot by what γ*
// changes over the interval the pair serves, [t + lead − interval, t + lead].
int L_pivot_predict(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {  // stack: [opts, key, value]
    const char* key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
    if (std::strcmp(key, "t") != 0 && std::strcmp(key, "interval_s") != 0 && std::strcmp(key, "tau_s") != 0) {
      return luaL_error(L, "pivot.predict: unknown argument '%s' (expected t, interval_s, tau_s)", key);
    }
    lua_pop(L, 1);
  }
  const control::Session& s = EngineOf(L)->session;
  lua_getfield(L, 1, "t");
  if (lua_isnil(L, -1)) return luaL_error(L, "pivot.predict: argument 't' is required");
  const double t = TimeArg(L, lua_gettop(L), "pivot.predict: t");
  lua_getfield(L, 1, "interval_s");
  const double interval = luaL_optnumber(L, -1, s.scenario().control.pivot.interval_s);
  lua_getfield(L, 1, "tau_s");
  const double tau = luaL_optnumber(L, -1, s.pivot_controller().tau_s());
  if (!(interval > 0.0) || !std::isfinite(interval)) return luaL_error(L, "pivot.predict: interval_s must be > 0");
  if (!(tau > 0.0) || !std::isfinite(tau)) return luaL_error(L, "pivot.predict: tau_s must be > 0");
  const control::PivotPairCommand c = s.pivot_controller().Predict(t, interval, s.reference(), tau);
  lua_createtable(L, 0, 6);
  SetNumber(L, "rate_deg_s", deg(c.rate_rad_s));
  SetNumber(L, "tau_s", c.tau_s);
  SetNumber(L, "gap_s", c.gap_s);
  SetNumber(L, "delta_deg", deg(c.delta_rad));
  SetNumber(L, "roll_now_deg", deg(c.roll_now_rad));
  SetNumber(L, "roll_target_deg", deg(c.roll_target_rad));
  return 1;
}


const ApiFunction kTimeGlobals[] = {
    {"now", L_now, "()", "Simulated seconds since the run started."},
    {"utc", L_utc, "([t])", "ISO 8601 UTC of `t` (default now) from the scenario epoch."},
    {"fmt_time", L_fmt_time, "([t])", "`\"1d02:03:04\"` / `\"02:03:04\"`: a time tag the operator language reads."},
    {"run_end", L_run_end, "()", "When a headless run ends, s; nil in the console."},
    {"time_since_node", L_time_since_node, "([t])", "Seconds since the last ascending node (Eq. 8)."},
    {"ref", L_ref, "([t])",
     "The reference attitudes at `t`: `roll_deg`, `pitch_deg`, `yaw_deg` (paper, -Eqs. 5-7), their rates "
     "`roll_rate_deg_s`, `pitch_rate_deg_s`, `yaw_rate_deg_s`, the exact geometric `roll_geo_deg`, "
     "`pitch_geo_deg`, `yaw_geo_deg`, `dlat_deg`, `dlon_deg`, `t_node_s`, and `pivot_deg`, the ideal pivot."},
};

const ApiFunction kPivot[] = {
    {"ideal_deg", L_pivot_ideal, "([t])",
     "γ*(t) = ψ̇_ref(t)/ω0 - φ_ref(t), deg: the pivot that holds the roll on its reference with the momentum "
     "on the Earth's axis (the yaw tracking)."},
    {"predict", L_pivot_predict, "{t = T [, interval_s = I, tau_s = τ]}",
     "The ground loop's open-loop prediction of the pivot pair at `T`: `{rate_deg_s, tau_s, gap_s, delta_deg, "
     "roll_now_deg, roll_target_deg}`; it moves the pivot by γ*(T + L) - γ*(T + L - I) (L the scenario's "
     "`lead_s`; I, τ default to the scenario's)."},
};

const ApiFunction kOrbit[] = {
    {"elements", L_orbit_elements, "([t])", "`{a_km, e, i_deg, raan_deg, argp_deg, nu_deg, t_s}` osculating at `t`."},
    {"next_ascending_node", L_next_ascending_node, "([t])", "The next ascending node crossing after `t`, s."},
    {"next_descending_node", L_next_descending_node, "([t])", "The next descending node crossing after `t`, s."},
    {"time_since_node", L_time_since_node, "([t])", "As `time_since_node`."},
    {"update", L_orbit_update, "(path)",  // issue 13
     "Replaces the ground's orbit knowledge from a CCSDS OPM; a relative path is looked up in the working "
     "directory, then in the procedures folder."},
};

}  // namespace

const ApiLibrary& TimeGlobals() {
  static const ApiLibrary lib{nullptr, kTimeGlobals, "Time and the reference",
                              "Times are seconds since the run started; wherever a time is taken, a time tag "
                              "string works too: `\"5400\"`, `\"90m\"`, `\"1.5h\"`, `\"1d06:00:00\"`, "
                              "`\"+00:30:00\"` (relative to now)."};
  return lib;
}

const ApiLibrary& OrbitLibrary() {
  static const ApiLibrary lib{"orbit", kOrbit, "The orbit", ""};
  return lib;
}


const ApiLibrary& PivotLibrary() {
  static const ApiLibrary lib{"pivot", kPivot, "The ideal pivot", ""};
  return lib;
}

}  // namespace tiltops::scripting
