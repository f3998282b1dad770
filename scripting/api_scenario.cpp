// The procedure API: `scenario`, a read-only copy of the session's scenario in user units.
#include "scripting/api_support.hpp"

#include "control/session.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {

// What `tiltops help api` says of `scenario`; a test holds it to name every field built below.
const char* const kScenarioTableDoc =
    "The session's scenario, read-only, in the scenario file's units (`tiltops help scenario`): `name`, "
    "`description`, `seed`, `telemetry_period_s`, `half_nutation_s`, `omega0_rad_s`, `feedback`, "
    "`uplink_delay_s`, `tolerances{roll_max_deg, pitch_rms_deg, yaw_max_deg, settle_s, eirp_loss_max_dB, "
    "pol_error_max_deg}`, `pivot{enabled, interval_s, first_s, tau_s, lead_s, mode, update_s, max_deg, "
    "rate_max_deg_s}`, `torquer{enabled, update_s, threshold_deg, delay_s, law, dipole_Am2, skew_deg}`, "
    "`pitch{enabled, update_s, profile}`, `wheel{h_nominal_Nms, h_min_Nms, h_max_Nms, torque_max_Nm}`, "
    "`inertia_kgm2{Ix, Iy, Iz}`, `orbit{epoch_utc, a_km, e, i_deg, raan_deg, argp_deg, nu_deg}`.";

void BuildScenarioTable(lua_State* L, const control::Session& s) {
  const sim::Scenario& sc = s.scenario();
  lua_newtable(L);  // stack: [api, scenario]
  SetString(L, "name", sc.name);
  SetString(L, "description", sc.description);
  SetNumber(L, "seed", static_cast<double>(sc.seed));
  SetNumber(L, "telemetry_period_s", sc.sensors.telemetry_period_s);
  SetNumber(L, "half_nutation_s", s.half_nutation_s());
  SetNumber(L, "omega0_rad_s", s.reference().omega0());
  SetString(L, "feedback", sc.control.feedback == sim::FeedbackSource::kTruth ? "truth" : "estimate");
  SetNumber(L, "uplink_delay_s", sc.control.uplink_delay_s);
  lua_createtable(L, 0, 4);
  SetNumber(L, "roll_max_deg", deg(sc.tolerances.roll_max_rad));
  SetNumber(L, "pitch_rms_deg", deg(sc.tolerances.pitch_rms_rad));
  SetNumber(L, "yaw_max_deg", deg(sc.tolerances.yaw_max_rad));
  SetNumber(L, "settle_s", sc.tolerances.settle_s);
  SetNumber(L, "eirp_loss_max_dB", sc.tolerances.eirp_loss_max_dB);  // issue 14
  SetNumber(L, "pol_error_max_deg", deg(sc.tolerances.pol_error_max_rad));
  lua_setfield(L, -2, "tolerances");
  lua_createtable(L, 0, 8);
  SetBool(L, "enabled", sc.control.pivot.enabled);
  SetNumber(L, "interval_s", sc.control.pivot.interval_s);
  SetNumber(L, "first_s", sc.control.pivot.first_s);
  SetNumber(L, "tau_s", sc.control.pivot.tau_s);
  SetNumber(L, "lead_s", sc.control.pivot.lead_s);
  SetString(L, "mode", sc.control.pivot.mode == sim::PivotMode::kContinuous ? "continuous" : "pairs");
  SetNumber(L, "update_s", sc.control.pivot.update_s);
  SetNumber(L, "max_deg", deg(sc.spacecraft.pivot_max_rad));
  SetNumber(L, "rate_max_deg_s", deg(sc.spacecraft.pivot_rate_max_rad_s));
  lua_setfield(L, -2, "pivot");
  lua_createtable(L, 0, 8);
  SetBool(L, "enabled", sc.control.torquer.enabled);
  SetNumber(L, "update_s", sc.control.torquer.update_s);
  SetNumber(L, "threshold_deg", deg(sc.control.torquer.threshold_rad));
  SetNumber(L, "delay_s", s.torquer_logic().delay_s());
  SetString(L, "law", sc.control.torquer.law == sim::TorquerLaw::kMomentum ? "momentum" : "paper");
  SetNumber(L, "dipole_Am2", sc.spacecraft.torquer_dipole_Am2);
  SetNumber(L, "skew_deg", deg(sc.spacecraft.torquer_skew_rad));
  lua_setfield(L, -2, "torquer");
  lua_createtable(L, 0, 3);
  SetBool(L, "enabled", sc.control.pitch.enabled);
  SetNumber(L, "update_s", sc.control.pitch.update_s);
  SetString(L, "profile", sc.control.pitch.profile == sim::PitchProfile::kRamp ? "ramp" : "step");  // issue 10
  lua_setfield(L, -2, "pitch");
  lua_createtable(L, 0, 4);
  SetNumber(L, "h_nominal_Nms", sc.spacecraft.h_nominal_Nms);
  SetNumber(L, "h_min_Nms", sc.spacecraft.h_min_Nms);
  SetNumber(L, "h_max_Nms", sc.spacecraft.h_max_Nms);
  SetNumber(L, "torque_max_Nm", sc.spacecraft.wheel_torque_max_Nm);
  lua_setfield(L, -2, "wheel");
  lua_createtable(L, 0, 3);
  SetNumber(L, "Ix", sc.spacecraft.Ix);
  SetNumber(L, "Iy", sc.spacecraft.Iy);
  SetNumber(L, "Iz", sc.spacecraft.Iz);
  lua_setfield(L, -2, "inertia_kgm2");
  const sim::OrbitElements& el = sc.orbit.elements;
  lua_createtable(L, 0, 7);
  SetString(L, "epoch_utc", sc.orbit.epoch_utc);
  SetNumber(L, "a_km", el.a_m / 1000.0);
  SetNumber(L, "e", el.e);
  SetNumber(L, "i_deg", deg(el.i_rad));
  SetNumber(L, "raan_deg", deg(el.raan_rad));
  SetNumber(L, "argp_deg", deg(el.argp_rad));
  SetNumber(L, "nu_deg", deg(el.nu_rad));
  lua_setfield(L, -2, "orbit");
  MakeReadOnlyDeep(L, "scenario");
  lua_setfield(L, -2, "scenario");
}

}  // namespace tiltops::scripting
