// The scenario's service section (issue 14): orbit.slot_lon_deg, tolerances.eirp_loss_max_dB
// and pol_error_max_deg, service = {target, beam, polarization}, stations = { {...}, ... }.
// The model they feed is service/service.hpp; the fields are documented in
// procedures/scenarios/README.md.
#include "scripting/scenario_schema.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/orbit_checks.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting::scenario {


constexpr double kSlotToleranceDeg = 0.05;

void ReadSlot(Reader& r, sim::OrbitParams& orbit) {
  const Value* v = r.Get("slot_lon_deg");
  if (v == nullptr) return;
  Num slot = r.Number("slot_lon_deg", kDeg).In(-360.0, 360.0, true, true);
  const sim::OrbitElements& el = orbit.elements;
  // An orbit that fails its own checks (sim/orbit_checks.hpp, reported by ValidateScenario)
  // has no slot to compare with: its own message is the one to read.
  if (!slot.ok || orbit.epoch_utc.empty() || !(el.a_m > kEarthRadius_m) || !(el.e >= 0.0 && el.e < 1.0) ||
      !sim::CheckOrbit(orbit).empty()) {
    if (slot.ok) orbit.slot_lon_rad = rad(*slot);
    return;
  }
  orbit.slot_lon_rad = rad(*slot);
  const double mismatch = deg(sim::SlotMismatchRad(orbit, orbit.slot_lon_rad));
  if (mismatch > kSlotToleranceDeg) {
    const double lm = deg(sim::Ephemeris(orbit).MeanLongitudeRad(0.0));
    slot.Require(false, "must agree with the elements within " + FormatNumber(kSlotToleranceDeg) +
                            " deg: at epoch " + orbit.epoch_utc + " they put the mean longitude at " +
                            FormatNumber(std::round(lm * 1e4) / 1e4) + " deg E (IAU 2006/2000A), " +
                            FormatNumber(std::round(mismatch * 1e4) / 1e4) + " deg from the slot");
  }
}

void ReadServiceTolerances(Reader& r, sim::Tolerances& tol) {
  tol.eirp_loss_max_dB = *r.NumberOr("eirp_loss_max_dB", tol.eirp_loss_max_dB).Positive();
  tol.pol_error_max_rad = rad(*r.NumberOr("pol_error_max_deg", deg(tol.pol_error_max_rad)).Positive());
}

Num Latitude(Reader& r, std::string_view key) { return r.Number(key, kDeg).In(-90.0, 90.0, true, true); }
Num Longitude(Reader& r, std::string_view key) { return r.Number(key, kDeg).In(-180.0, 360.0, true, true); }

void ReadStation(Checker& checker, const Value& item, const std::string& path, sim::StationParams& st) {
  if (item.kind != Value::Kind::kTable) {
    checker.Error(path + " must be a table {name, lat_deg, lon_deg, ...}, got " + Describe(item), item.origin);
    return;
  }
  Reader r(checker, item.table.get(), path, item.origin);
  st.name = r.String("name", "a station name (letters, digits, _)").value_or("");
  const bool name_ok = !st.name.empty() && std::all_of(st.name.begin(), st.name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
  if (r.Get("name") != nullptr && r.Get("name")->kind == Value::Kind::kString && !name_ok) {
    r.Invalid("name", *r.Get("name"), "a name of letters, digits and _", "it becomes a telemetry column");
  }
  st.lat_rad = rad(*Latitude(r, "lat_deg"));
  st.lon_rad = rad(*Longitude(r, "lon_deg"));
  st.alt_m = *r.NumberOr("alt_m", 0.0).In(-500.0, 9000.0, true, true);
  st.antenna_diameter_m = *r.Number("antenna_diameter_m", "m").Positive();
  st.frequency_GHz = *r.Number("frequency_GHz", "GHz").Positive();
  st.loss_limit_dB = *r.NumberOr("loss_limit_dB", st.loss_limit_dB).Positive();
  st.step_threshold_dB = *r.NumberOr("step_threshold_dB", st.step_threshold_dB).Positive();
  st.program_step_s = *r.NumberOr("program_step_s", st.program_step_s).Positive();
  if (const Value* t = r.Get("tracking"); t == nullptr) {
    st.tracking = sim::TrackingMode::kFixed;
  } else if (const auto mode = r.Choice("tracking", {"fixed", "step", "program"})) {
    st.tracking = *mode == "fixed" ? sim::TrackingMode::kFixed
                  : *mode == "step" ? sim::TrackingMode::kStep
                                    : sim::TrackingMode::kProgram;
  }
  r.Finish();
}

// The beam's aim point must see the satellite: seen from the target, the slot (on the
// equator at the slot's longitude, at the orbit's radius: where a fixed antenna points, as in
// service/service.hpp) must be above the geodetic horizon. Beyond it the boresight would have
// to look past the Earth's limb to reach the target; the beam geometry has no answer there.
void CheckTargetVisible(Reader& target, Num& lat_deg, Num& lon_deg, const sim::OrbitParams& orbit) {
  const sim::OrbitElements& el = orbit.elements;
  if (!lat_deg.ok || !lon_deg.ok || orbit.epoch_utc.empty() || !(el.a_m > kEarthRadius_m) ||
      !(el.e >= 0.0 && el.e < 1.0)) {
    return;  // the orbit's own errors are reported where it is read
  }
  const double slot = std::isfinite(orbit.slot_lon_rad) ? orbit.slot_lon_rad : sim::Ephemeris(orbit).MeanLongitudeRad(0.0);
  const Eigen::Vector3d sat(el.a_m * std::cos(slot), el.a_m * std::sin(slot), 0.0);
  const double el_deg = deg(sim::LookAngles(rad(*lat_deg), rad(*lon_deg), 0.0, sat).el_rad);
  if (el_deg >= 0.0) return;
  const double lon_slot = std::remainder(deg(slot), 360.0);
  target.checker()->Error(
      fmt::format("{} = {}, {} = {} must be visible from the slot ({:.3f} deg E, radius {:.1f} km): the satellite is "
                  "at elevation {:.2f} deg there, below the horizon (beyond the Earth's limb)",
                  target.PathOf("lat_deg"), FormatNumber(*lat_deg), target.PathOf("lon_deg"), FormatNumber(*lon_deg),
                  lon_slot, el.a_m / 1e3, el_deg),
      lat_deg.origin);
}

void ReadService(Reader& top, const sim::OrbitParams& orbit, sim::ServiceParams& sv) {
  Reader r = top.Sub("service", false);
  if (r.present()) {
    Reader target = r.Sub("target", false);
    if (target.present()) {
      sv.target_given = true;
      Num lat = Latitude(target, "lat_deg"), lon = Longitude(target, "lon_deg");
      sv.target_lat_rad = rad(*lat);
      sv.target_lon_rad = rad(*lon);
      CheckTargetVisible(target, lat, lon, orbit);
      target.Finish();
    }
    Reader beam = r.Sub("beam", false);
    sv.peak_eirp_dBW = *beam.NumberOr("peak_eirp_dBW", sv.peak_eirp_dBW);
    sv.beamwidth_3dB_rad = rad(*beam.NumberOr("beamwidth_3dB_deg", deg(sv.beamwidth_3dB_rad)).In(0.0, 90.0, false, true));
    beam.Finish();
    Reader pol = r.Sub("polarization", false);
    if (pol.present()) {
      pol.Choice("kind", {"linear"});
      sv.pol_angle_rad = rad(*pol.NumberOr("angle_deg", 0.0).In(-90.0, 90.0, true, true));
    }
    pol.Finish();
    r.Finish();
  }
  const Value* list = top.Get("stations");
  if (list == nullptr) return;
  if (list->kind != Value::Kind::kTable || !list->table->fields.empty()) {
    top.WrongType("stations", *list, "a list of station tables { {name = ..., lat_deg = ...}, ... }");
    return;
  }
  for (std::size_t i = 0; i < list->table->items.size(); ++i) {
    sim::StationParams st;
    ReadStation(*top.checker(), list->table->items[i], "stations[" + std::to_string(i + 1) + "]", st);
    for (const sim::StationParams& other : sv.stations) {
      if (!st.name.empty() && other.name == st.name) {
        top.checker()->Error("stations[" + std::to_string(i + 1) + "].name " + Quote(st.name) + " is used twice");
      }
    }
    sv.stations.push_back(std::move(st));
  }
}


}  // namespace tiltops::scripting::scenario
