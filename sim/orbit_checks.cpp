#include "sim/orbit_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "sim/ephemeris.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {

std::string CheckSlot(const OrbitParams& orbit, double slot_lon_rad) {
  if (!std::isfinite(slot_lon_rad)) return {};
  const double mismatch = deg(SlotMismatchRad(orbit, slot_lon_rad));
  if (mismatch <= kSlotTolerance_deg) return {};
  return fmt::format("the orbit must keep the slot orbit.slot_lon_deg = {:.4f} deg E within {} deg: at epoch {} its "
                     "mean longitude is {:.4f} deg from it",
                     deg(slot_lon_rad), kSlotTolerance_deg, orbit.epoch_utc, mismatch);
}

std::vector<std::string> CheckOrbit(const OrbitParams& orbit) {
  std::vector<std::string> out;
  const OrbitElements& el = orbit.elements;
  const double a_km = el.a_m / 1000.0, i_deg = deg(el.i_rad);
  const double re_km = kEarthRadius_m / 1000.0;
  if (!std::isfinite(a_km) || !std::isfinite(el.e) || !std::isfinite(i_deg)) {
    out.push_back(fmt::format("orbit: the elements must be finite, got a = {} km, e = {}, i = {} deg", a_km, el.e, i_deg));
    return out;
  }
  const double perigee_km = a_km * (1.0 - el.e);
  if (!(perigee_km > re_km + kPerigeeMargin_km)) {
    out.push_back(fmt::format("orbit: the perigee a·(1 − e) = {:.1f} km must be above the Earth's radius + {} km = "
                              "{:.1f} km (a = {:.1f} km, e = {})",
                              perigee_km, kPerigeeMargin_km, re_km + kPerigeeMargin_km, a_km, el.e));
  }
  if (!(a_km >= kGeoRadius_km - kGeoBand_km && a_km <= kGeoRadius_km + kGeoBand_km)) {
    out.push_back(fmt::format("orbit.a_km must be in [{}, {}] km (a geosynchronous-class orbit: the model takes the "
                              "orbit rate as the Earth's), got {}",
                              kGeoRadius_km - kGeoBand_km, kGeoRadius_km + kGeoBand_km, a_km));
  }
  if (!(el.e >= 0.0 && el.e <= kMaxEccentricity)) {
    out.push_back(fmt::format("orbit.e must be in [0, {}] (near-circular), got {}", kMaxEccentricity, el.e));
  }
  if (i_deg > 90.0) {
    out.push_back(fmt::format("orbit.i_deg = {} is a retrograde orbit; tiltops flies an inclined geosynchronous "
                              "orbit, i in [0, {}] deg",
                              i_deg, kMaxInclination_deg));
  } else if (!(i_deg >= 0.0 && i_deg <= kMaxInclination_deg)) {
    out.push_back(fmt::format("orbit.i_deg must be in [0, {}] deg (an inclined geosynchronous orbit), got {}",
                              kMaxInclination_deg, i_deg));
  }
  if (out.empty()) {
    if (std::string slot = CheckSlot(orbit, orbit.slot_lon_rad); !slot.empty()) out.push_back(std::move(slot));
  }
  return out;
}

void ValidateOrbit(const OrbitParams& orbit, const std::string& source) {
  const std::vector<std::string> problems = CheckOrbit(orbit);
  if (problems.empty()) return;
  std::string msg;
  for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + source + ": " + p;
  throw std::invalid_argument(msg);
}

OrbitParams AdoptMessageOrbit(const OrbitParams& scenario_orbit, const OrbitParams& message, const std::string& source) {
  OrbitParams o = message;
  o.model = scenario_orbit.model;
  o.slot_lon_rad = scenario_orbit.slot_lon_rad;
  ValidateOrbit(o, source);
  return o;
}

}  // namespace tiltops::sim
