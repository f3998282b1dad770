#include "sim/scenario_validation.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "sim/orbit_checks.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

thread_local std::vector<ModelBound>* g_bounds = nullptr;  // CheckScenarioBounds' `bounds`, for one call

// "PATH must be in [lo, hi] UNIT (why), got V" unless lo <= v <= hi.
void InRange(std::vector<std::string>& out, const char* path, double v, double lo, double hi, const char* unit,
             const char* why = "", const char* hi_text = "") {
  if (g_bounds != nullptr) g_bounds->push_back({path, lo, hi, hi_text});
  if (v >= lo && v <= hi) return;
  out.push_back(fmt::format("{} must be in [{}, {}] {}{}, got {}", path, lo, hi, unit, why, v));
}

}  // namespace

std::vector<std::string> CheckScenarioBounds(const Scenario& s, std::vector<ModelBound>* bounds) {
  std::vector<std::string> out = CheckOrbit(s.orbit);  // the checks every orbit route shares (sim/orbit_checks.hpp)
  g_bounds = bounds;
  if (bounds != nullptr) {  // CheckOrbit's own (sim/orbit_checks.hpp)
    bounds->push_back({"orbit.a_km", kGeoRadius_km - kGeoBand_km, kGeoRadius_km + kGeoBand_km, ""});
    bounds->push_back({"orbit.e", 0.0, kMaxEccentricity, ""});
    bounds->push_back({"orbit.i_deg", 0.0, kMaxInclination_deg, ""});
  }
  InRange(out, "sensors.telemetry_period_s", s.sensors.telemetry_period_s, 0.1, 600.0, "s");
  InRange(out, "control.pitch.update_s", s.control.pitch.update_s, 1.0, 3600.0, "s");
  InRange(out, "control.torquer.update_s", s.control.torquer.update_s, 1.0, 3600.0, "s");
  InRange(out, "control.torquer.delay_s", s.control.torquer.delay_s, 0.0, 3600.0, "s");
  InRange(out, "control.pivot.interval_s", s.control.pivot.interval_s, 60.0, 86400.0, "s");
  InRange(out, "control.pivot.lead_s", s.control.pivot.lead_s, 0.0, s.control.pivot.interval_s, "s",
          " (at most one interval)", "control.pivot.interval_s");
  InRange(out, "control.uplink_delay_s", s.control.uplink_delay_s, 0.0, 600.0, "s");
  // issue 26: every number a bounded range, so that 1e300 or 1e-300 (finite, positive) is a
  // typo refused here, not minutes of work or an inf in a CSV. Ranges are generous: they
  // bound what the model can mean, not what a particular satellite does.
  InRange(out, "control.pivot.first_s", s.control.pivot.first_s, 0.0, 3650.0 * 86400.0, "s");
  InRange(out, "control.pivot.update_s", s.control.pivot.update_s, 1.0, 86400.0, "s");
  InRange(out, "tolerances.settle_s", s.tolerances.settle_s, 0.0, 3650.0 * 86400.0, "s");
  const SpacecraftParams& sc = s.spacecraft;
  for (const auto& [path, v] : {std::pair{"spacecraft.inertia_kgm2.Ix", sc.Ix}, std::pair{"spacecraft.inertia_kgm2.Iy", sc.Iy},
                                std::pair{"spacecraft.inertia_kgm2.Iz", sc.Iz}}) {
    InRange(out, path, v, 1.0, 1e6, "kg·m²");
  }
  InRange(out, "spacecraft.wheel.h_max_Nms", sc.h_max_Nms, 0.0, 1e4, "N·m·s");
  InRange(out, "spacecraft.wheel.torque_max_Nm", sc.wheel_torque_max_Nm, 0.0, 100.0, "N·m");
  InRange(out, "spacecraft.pivot.rate_max_deg_s", deg(sc.pivot_rate_max_rad_s), 0.0, 10.0, "deg/s");
  InRange(out, "spacecraft.torquer.dipole_Am2", sc.torquer_dipole_Am2, 0.0, 1e4, "A·m²");
  InRange(out, "environment.field_Bz_nT", s.environment.field_Bz_T * 1e9, -1e5, 1e5, "nT");
  InRange(out, "environment.solar_torque_Nm", s.environment.solar_torque_Nm, 0.0, 1.0, "N·m");
  InRange(out, "sensors.earth_sensor_noise_var_rad2", s.sensors.earth_sensor_noise_var_rad2, 0.0, 1.0, "rad²");
  InRange(out, "sensors.wheel_noise_var_Nms2", s.sensors.wheel_noise_var_Nms2, 0.0, 1e4, "(N·m·s)²");
  InRange(out, "integrator.rtol", s.integrator.rtol, 1e-14, 0.1, "");
  InRange(out, "tolerances.eirp_loss_max_dB", s.tolerances.eirp_loss_max_dB, 0.0, 60.0, "dB");
  InRange(out, "service.beam.peak_eirp_dBW", s.service.peak_eirp_dBW, -50.0, 150.0, "dBW");
  for (std::size_t k = 0; k < s.service.stations.size(); ++k) {
    const StationParams& st = s.service.stations[k];
    const std::string at = fmt::format("stations[{}].", k + 1);
    InRange(out, (at + "frequency_GHz").c_str(), st.frequency_GHz, 0.1, 300.0, "GHz", " (radio frequencies)");
    InRange(out, (at + "antenna_diameter_m").c_str(), st.antenna_diameter_m, 0.1, 100.0, "m");
    InRange(out, (at + "loss_limit_dB").c_str(), st.loss_limit_dB, 0.0, 60.0, "dB");
    InRange(out, (at + "step_threshold_dB").c_str(), st.step_threshold_dB, 0.0, 60.0, "dB");
    InRange(out, (at + "program_step_s").c_str(), st.program_step_s, 1.0, 86400.0, "s");
  }
  g_bounds = nullptr;
  return out;
}

void ValidateScenario(const Scenario& s, const std::string& file) {
  const std::vector<std::string> problems = CheckScenarioBounds(s);
  if (problems.empty()) return;
  std::string msg;
  for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + ("scenario " + file + ": ") + p;
  throw std::invalid_argument(msg);
}

}  // namespace tiltops::sim
