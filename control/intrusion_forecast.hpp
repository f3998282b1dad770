// The ground's forecast of Sun and Moon intrusions in the Earth sensor (issue 11,
// procedures/sensor_intrusion.lua): the windows in which the body stands within the
// detector's field of the Earth's limb, |α − ρ| < w (sim/faults.hpp gives the geometry:
// α the body's angle from nadir, ρ = asin(R⊕/r) the Earth's angular radius), from the
// ground's orbit (the scenario's elements and epoch) and the Sun/Moon ephemeris. The same
// geometry the truth's intrusion follows, evaluated on what the ground knows: an operator
// predicts intrusions from the ephemeris, as real ground systems do.
#pragma once

#include <vector>

#include "sim/fault_spec.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

struct IntrusionWindow {
  double from_s = 0.0, to_s = 0.0;  // the body in the sensor's view on [from, to]
  double peak_s = 0.0;              // the time of the largest weight (the body on the limb)
};

// Windows of `body` over [from_s, to_s], found on a step_s grid and refined to 1 s.
std::vector<IntrusionWindow> PredictIntrusionWindows(const sim::Scenario& scenario, sim::FaultBody body, double from_s,
                                                     double to_s, double step_s = 30.0);

}  // namespace tiltops::control
