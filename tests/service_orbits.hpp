// The orbits the service tests fly (tests/service, tests/control/service_target_test.cpp).
#pragma once

#include <cmath>

#include "sim/earth.hpp"
#include "sim/scenario.hpp"
#include "sim/units.hpp"

namespace tiltops::testing {

// The geostationary radius: n = ω⊕.
inline const double kSyncRadius_m = std::cbrt(kMuEarth_m3_s2 / (kEarthRate_rad_s * kEarthRate_rad_s));

// The paper's orbit (i = 2°) at the epoch that puts it at 116° E, with a 3° beam.
inline sim::Scenario PaperOrbit() {
  sim::Scenario s;
  s.orbit.epoch_utc = "2026-03-19T22:59:41Z";
  s.orbit.epoch_unix_s = sim::ParseIsoUtc(s.orbit.epoch_utc);
  s.orbit.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  s.orbit.slot_lon_rad = rad(116.0);
  s.service.beamwidth_3dB_rad = rad(3.0);
  return s;
}

}  // namespace tiltops::testing
