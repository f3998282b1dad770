// The procedure API of issue 11: the filter's Earth-sensor mask (ekf.*) and the detectors
// (detection.*) that the recovery procedures (procedures/telemetry_gap.lua,
// pivot_anomaly.lua, sensor_intrusion.lua) read and act on.
//
//   ekf.mask_earth_sensor(from, to) -> message   frames in [from, to) update h only
//   ekf.earth_sensor_masked([t]) -> bool         (t: now)
//   detection.alarm(key) -> table | nil          the latest alarm on the board with that key
//                                                ("command_unverified" matches every #id)
//   detection.realign_pivot()                    the next frame's pivot becomes the expected one
//   detection.expected_pivot_deg() -> number|nil the pivot the ground's command record expects
//   detection.verification() -> table            {verified, failed, pending, unchecked}
//   detection.intrusion_windows(body, from, to)  {from, to, peak_s} per window in which "sun" or
//                                                "moon" is in the Earth sensor's view (control/intrusion_forecast.hpp)
#include "scripting/api_support.hpp"

#include <cmath>
#include <string>

#include "control/intrusion_forecast.hpp"
#include "control/session.hpp"

namespace tiltops::scripting {

namespace {

int L_ekf_mask_earth_sensor(lua_State* L) {
  const double from = TimeArg(L, 1, "ekf.mask_earth_sensor: from");
  const double to = TimeArg(L, 2, "ekf.mask_earth_sensor: to");
  EngineState* e = EngineOf(L);
  std::string text;
  ErrorText err;
  {
    try {
      text = e->session.MaskEarthSensor(from, to, e->name);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "ekf.mask_earth_sensor: %s", err.text);
  lua_pushlstring(L, text.data(), text.size());
  return 1;
}

int L_ekf_earth_sensor_masked(lua_State* L) {
  EngineState* e = EngineOf(L);
  const double t = OptTime(L, 1, "ekf.earth_sensor_masked");
  lua_pushboolean(L, e->session.ekf().EarthSensorMasked(t));
  return 1;
}

bool KeyMatches(const std::string& key, const char* name) {
  const std::string n = name;
  return key == n || (key.size() > n.size() && key.compare(0, n.size(), n) == 0 && key[n.size()] == '#');
}

int L_detection_alarm(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  const auto& alarms = EngineOf(L)->session.alarms();
  const control::Alarm* latest = nullptr;
  for (const control::Alarm& a : alarms) {
    if (KeyMatches(a.key, name) && (latest == nullptr || a.t_raised >= latest->t_raised)) latest = &a;
  }
  if (latest == nullptr) {
    lua_pushnil(L);
    return 1;
  }
  lua_createtable(L, 0, 8);
  SetString(L, "key", latest->key);
  SetString(L, "text", latest->text);
  SetString(L, "procedure", latest->procedure);
  SetString(L, "level", control::ToString(latest->level));
  SetNumber(L, "t_s", latest->t_raised);
  SetNumber(L, "value", latest->value);
  SetBool(L, "active", latest->active);
  SetBool(L, "acknowledged", latest->acknowledged);
  return 1;
}

int L_detection_realign_pivot(lua_State* L) {
  EngineState* e = EngineOf(L);
  ErrorText err;
  {
    try {
      e->session.RealignPivot(e->name);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "detection.realign_pivot: %s", err.text);
  return 0;
}

int L_detection_expected_pivot_deg(lua_State* L) {
  const control::Session& s = EngineOf(L)->session;
  const double g = s.detection().ExpectedPivotDeg(s.time());
  if (std::isfinite(g)) lua_pushnumber(L, g);
  else lua_pushnil(L);
  return 1;
}

// detection.intrusion_windows(body, from, to) -> { {from, to, peak_s}, ... }
int L_detection_intrusion_windows(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  const double from = TimeArg(L, 2, "detection.intrusion_windows: from");
  const double to = TimeArg(L, 3, "detection.intrusion_windows: to");
  const std::string body_name = name;
  if (body_name != "sun" && body_name != "moon") {
    return luaL_error(L, "detection.intrusion_windows: body must be \"sun\" or \"moon\", got \"%s\"", name);
  }
  if (!(to - from <= 30.0 * 86400.0)) return luaL_error(L, "detection.intrusion_windows: at most 30 days at a time");
  std::vector<control::IntrusionWindow> windows;
  ErrorText err;
  {
    try {
      windows = control::PredictIntrusionWindows(EngineOf(L)->session.scenario(),
                                                 body_name == "sun" ? sim::FaultBody::kSun : sim::FaultBody::kMoon, from, to);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "detection.intrusion_windows: %s", err.text);
  lua_createtable(L, static_cast<int>(windows.size()), 0);
  lua_Integer i = 0;
  for (const control::IntrusionWindow& w : windows) {
    lua_createtable(L, 0, 3);
    SetNumber(L, "from", w.from_s);
    SetNumber(L, "to", w.to_s);
    SetNumber(L, "peak_s", w.peak_s);
    lua_rawseti(L, -2, ++i);
  }
  return 1;
}

int L_detection_verification(lua_State* L) {
  const std::array<int, 4> n = EngineOf(L)->session.VerificationCounts();
  lua_createtable(L, 0, 4);
  SetNumber(L, "unchecked", n[0]);
  SetNumber(L, "pending", n[1]);
  SetNumber(L, "verified", n[2]);
  SetNumber(L, "failed", n[3]);
  return 1;
}

const ApiFunction kEkf[] = {
    {"mask_earth_sensor", L_ekf_mask_earth_sensor, "(from, to)",
     "Frames in [from, to) update the filter with the wheel momentum only; returns the log line."},
    {"earth_sensor_masked", L_ekf_earth_sensor_masked, "([t])", "Whether the Earth sensor is masked at `t` (now)."},
};

const ApiFunction kDetection[] = {
    {"alarm", L_detection_alarm, "(key)",
     "The latest alarm with that key (`\"command_unverified\"` matches every `#ID`): `{key, text, procedure, "
     "level, t_s, value, active, acknowledged}`, or nil."},
    {"realign_pivot", L_detection_realign_pivot, "()", "The next frame's telemetered pivot becomes the expected one."},
    {"expected_pivot_deg", L_detection_expected_pivot_deg, "()",
     "The pivot the ground's own command record expects now, deg (nil: none yet)."},
    {"verification", L_detection_verification, "()", "`{verified, failed, pending, unchecked}` command counts."},
    {"intrusion_windows", L_detection_intrusion_windows, "(body, from, to)",
     "`{from, to, peak_s}` per window in which `\"sun\"` or `\"moon\"` is in the Earth sensor's view (the "
     "ground's orbit, the ephemeris)."},
};

}  // namespace

const ApiLibrary& EkfLibrary() {
  static const ApiLibrary lib{"ekf", kEkf, "The filter's Earth-sensor mask", ""};
  return lib;
}

const ApiLibrary& DetectionLibrary() {
  static const ApiLibrary lib{"detection", kDetection, "Verification and detection",
                              "Every executed command is verified against telemetry "
                              "(control/command_verification.hpp): a handle's `verification`; a failed one raises "
                              "the alarm `command_unverified#ID`."};
  return lib;
}

}  // namespace tiltops::scripting
