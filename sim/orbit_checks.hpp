// The physical checks of an orbit, the same on every route an orbit comes in by (issue 26):
// a scenario's orbit block (sim::CheckScenarioBounds), orbit = { opm = ... } / { oem = ... },
// `run --opm`, a rewind's parent --opm, the operator's `orbit update FILE` and a procedure's
// orbit.update() (all through sim::OpmToOrbitParams, which calls ValidateOrbit).
//
//   perigee a·(1 − e) > the Earth's radius + 100 km (an orbit through the atmosphere or the
//                       Earth is not an orbit this console flies)
//   orbit.i_deg         [0, 15] deg: an inclined geosynchronous orbit; above 90 deg the
//                       orbit is retrograde and refused by that name
//   orbit.a_km          41164 … 43164 km: geosynchronous-class, the geostationary radius
//                       42164 km ± 1000 km (the model takes the orbit rate as the Earth's)
//   orbit.e             [0, 0.01]: near-circular (Eq. 8 is ω0 t from the node)
//   slot                when the scenario names one (orbit.slot_lon_deg), the orbit's mean
//                       longitude at its epoch within 0.05 deg of it
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace tiltops::sim {

inline constexpr double kGeoRadius_km = 42164.0;
inline constexpr double kGeoBand_km = 1000.0;
inline constexpr double kPerigeeMargin_km = 100.0;
inline constexpr double kMaxInclination_deg = 15.0;
inline constexpr double kMaxEccentricity = 0.01;
inline constexpr double kSlotTolerance_deg = 0.05;

// One message per problem ("orbit.a_km must be in [41164, 43164] km (...), got 7000");
// empty when the orbit is fit to fly. The slot is checked when orbit.slot_lon_rad is set.
std::vector<std::string> CheckOrbit(const OrbitParams& orbit);
// "" or the slot message (the mean longitude at the epoch more than 0.05 deg from slot).
std::string CheckSlot(const OrbitParams& orbit, double slot_lon_rad);
// Throws std::invalid_argument "SOURCE: problem" (one line each) unless CheckOrbit is empty.
void ValidateOrbit(const OrbitParams& orbit, const std::string& source);

// A scenario's orbit with its epoch and elements taken from a message (an OPM given with
// --opm): the scenario's orbit model (two_body, secular) and slot stay, and the message's
// orbit must keep the slot. Throws std::invalid_argument naming `source`.
OrbitParams AdoptMessageOrbit(const OrbitParams& scenario_orbit, const OrbitParams& message,
                              const std::string& source);

}  // namespace tiltops::sim
