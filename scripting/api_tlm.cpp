// The procedure API: telemetry (tlm, truth; procedures/README.md).
#include "scripting/api_support.hpp"

#include "control/session.hpp"
#include "control/telemetry_history.hpp"

namespace tiltops::scripting {

namespace {


// The channel named by argument idx (the registry's name -> index table).
control::Channel CheckChannel(lua_State* L, int idx, const char* what, bool truth_call) {
  EngineState* e = EngineOf(L);
  const char* name = luaL_checkstring(L, idx);
  lua_rawgeti(L, LUA_REGISTRYINDEX, e->channels_ref);  // stack: [..., channels]
  lua_pushvalue(L, idx);
  const int type = lua_rawget(L, -2);                  // stack: [..., channels, index]
  lua_remove(L, -2);                                   // stack: [..., index]
  if (type != LUA_TNUMBER) {
    lua_pop(L, 1);
    luaL_error(L, "%s: unknown telemetry channel '%s' (tlm.channels() lists them)", what, name);
    return control::kChT;
  }
  const auto c = static_cast<control::Channel>(lua_tointeger(L, -1));
  lua_pop(L, 1);
  if (control::InfoOf(c).truth && !e->options.instructor) {
    luaL_error(L, "%s: '%s' is a truth channel, readable only in the instructor view (operators see estimates: %s)",
               what, name, "e.g. roll_est_err_deg");
  }
  if (truth_call && !e->options.instructor) {
    luaL_error(L, "%s: truth() is readable only in the instructor view (tiltops run --instructor)", what);
  }
  return c;
}

const control::FrameRecord& LatestFrame(lua_State* L, const char* what) {
  const control::FrameRecord* f = EngineOf(L)->session.latest();
  if (f == nullptr) luaL_error(L, "%s: no telemetry yet (before the first frame)", what);
  return *f;
}

// tlm(name): __call of the tlm table, so (self, name).
int L_tlm_call(lua_State* L) {
  const control::Channel c = CheckChannel(L, 2, "tlm", false);
  lua_pushnumber(L, LatestFrame(L, "tlm")[static_cast<size_t>(c)]);
  return 1;
}

int L_truth(lua_State* L) {
  const control::Channel c = CheckChannel(L, 1, "truth", true);
  lua_pushnumber(L, LatestFrame(L, "truth")[static_cast<size_t>(c)]);
  return 1;
}

int L_tlm_get(lua_State* L) {
  const control::Channel c = CheckChannel(L, 1, "tlm.get", false);
  lua_pushnumber(L, LatestFrame(L, "tlm.get")[static_cast<size_t>(c)]);
  return 1;
}

int L_tlm_time(lua_State* L) {
  lua_pushnumber(L, LatestFrame(L, "tlm.time")[control::kChT]);
  return 1;
}

int L_tlm_at(lua_State* L) {
  const control::Channel c = CheckChannel(L, 1, "tlm.at", false);
  const double t = TimeArg(L, 2, "tlm.at");
  const control::TelemetryHistory& h = EngineOf(L)->session.history();
  if (h.empty() || h[0][control::kChT] > t) return luaL_error(L, "tlm.at: no telemetry at t=%f s", t);
  size_t i = h.LowerBound(t);
  if (i >= h.size() || h[i][control::kChT] > t) --i;  // the frame at or before t
  lua_pushnumber(L, h[i][static_cast<size_t>(c)]);
  return 1;
}

// tlm.stats(name, window_s) and the one-number forms tlm.max_abs/rms/mean/min/max.
// which: the statistic (0: the table).
int TlmStat(lua_State* L, int which) {
  const char* const names[] = {"tlm.stats", "tlm.max_abs", "tlm.rms", "tlm.mean", "tlm.min", "tlm.max"};
  const char* what = names[which];
  const control::Channel c = CheckChannel(L, 1, what, false);
  const double window = luaL_checknumber(L, 2);
  if (!(window >= 0.0)) return luaL_error(L, "%s: window must be >= 0 s, got %f", what, window);
  (void)LatestFrame(L, what);
  const control::TelemetryHistory::WindowStats s = EngineOf(L)->session.history().Stats(c, window);
  switch (which) {
    case 1: lua_pushnumber(L, s.max_abs); return 1;
    case 2: lua_pushnumber(L, s.rms); return 1;
    case 3: lua_pushnumber(L, s.mean); return 1;
    case 4: lua_pushnumber(L, s.min); return 1;
    case 5: lua_pushnumber(L, s.max); return 1;
    default: break;
  }
  lua_createtable(L, 0, 6);
  SetNumber(L, "min", s.min);
  SetNumber(L, "max", s.max);
  SetNumber(L, "mean", s.mean);
  SetNumber(L, "rms", s.rms);
  SetNumber(L, "max_abs", s.max_abs);
  SetNumber(L, "count", static_cast<double>(s.count));
  return 1;
}

int L_tlm_channels(lua_State* L) {
  const bool instructor = EngineOf(L)->options.instructor;
  lua_newtable(L);
  lua_Integer n = 0;
  for (int i = 0; i < control::kChannelCount; ++i) {
    const control::ChannelInfo& info = control::InfoOf(static_cast<control::Channel>(i));
    if (info.truth && !instructor) continue;
    lua_pushlstring(L, info.name.data(), info.name.size());
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}


int L_tlm_stats(lua_State* L) { return TlmStat(L, 0); }
int L_tlm_max_abs(lua_State* L) { return TlmStat(L, 1); }
int L_tlm_rms(lua_State* L) { return TlmStat(L, 2); }
int L_tlm_mean(lua_State* L) { return TlmStat(L, 3); }
int L_tlm_min(lua_State* L) { return TlmStat(L, 4); }
int L_tlm_max(lua_State* L) { return TlmStat(L, 5); }

const ApiFunction kTlm[] = {
    {"get", L_tlm_get, "(name)", "The latest frame's value of channel `name`."},
    {"at", L_tlm_at, "(name, t)", "The value of the frame at or before `t`."},
    {"stats", L_tlm_stats, "(name, window_s)",
     "`{min, max, mean, rms, max_abs, count}` over the frames of the last `window_s` seconds."},
    {"max_abs", L_tlm_max_abs, "(name, window_s)", "The largest |value| over the last `window_s` seconds."},
    {"rms", L_tlm_rms, "(name, window_s)", "The RMS over the last `window_s` seconds."},
    {"mean", L_tlm_mean, "(name, window_s)", "The mean over the last `window_s` seconds."},
    {"min", L_tlm_min, "(name, window_s)", "The minimum over the last `window_s` seconds."},
    {"max", L_tlm_max, "(name, window_s)", "The maximum over the last `window_s` seconds."},
    {"channels", L_tlm_channels, "()", "The channel names readable (no truth unless instructor)."},
    {"time", L_tlm_time, "()", "The latest frame's time, s."},
};

const ApiFunction kTlmGlobals[] = {
    {"truth", L_truth, "(name)", "The latest value of any channel, truth too: the instructor view only "
     "(`tiltops run --instructor`, tests with `instructor = true`)."},
};

}  // namespace

const ApiLibrary& TlmLibrary() {
  static const ApiLibrary lib{"tlm", kTlm, "Telemetry",
                              "Channel names are the columns of `telemetry.csv`. Operators never see truth: "
                              "operational procedures work on estimated errors (`roll_est_err_deg` = estimate "
                              "- reference).",
                              L_tlm_call, "(name)", "As `tlm.get(name)`."};
  return lib;
}

const ApiLibrary& TlmGlobals() {
  static const ApiLibrary lib{nullptr, kTlmGlobals, "Truth", ""};
  return lib;
}

}  // namespace tiltops::scripting
