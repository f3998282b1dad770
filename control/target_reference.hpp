// The exact geometric reference toward a ground target fixed on the rotating Earth (issue
// 14: service.target elsewhere than the slot's sub-satellite point): −x body at the target,
// z in the plane of the boresight and the Earth's axis, as 3-2-1 angles from the orbit frame
// (the construction of ReferenceModel's `geometric`, with the target in the ITRS and the
// Earth's orientation from sim/earth_orientation, IAU 2006/2000A: the axis is the CIP's,
// instead of an equatorial point moving with the mean longitude).
// The satellite's state comes from the ReferenceModel that follows the target: two-body or
// secular (issue 13), from the ground's latest orbit knowledge.
#pragma once

#include <Eigen/Dense>

#include "control/reference.hpp"
#include "sim/earth_orientation.hpp"
#include "sim/orbit.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

class TargetReference {
 public:
  // t_s = 0 is the orbit's epoch (the scenario's start); `orbit` gives the epoch and EOPs.
  TargetReference(const sim::OrbitParams& orbit, double lat_rad, double lon_rad);
  // The reference at t_s for the satellite at `s` (the simulator's inertial frame, the mean
  // equator and equinox of the epoch, as the ephemeris gives it).
  Attitude321 At(double t_s, const sim::CartesianState& s) const;

 private:
  sim::EarthOrientation earth_;
  Eigen::Vector3d target_ecef_;
};

}  // namespace tiltops::control
