// The exact geometric reference toward a ground target fixed on the rotating Earth (issue
// 14: service.target elsewhere than the slot's sub-satellite point): −x body at the target,
// z in the plane of the boresight and the Earth's axis, as 3-2-1 angles from the orbit frame
// (the construction of ReferenceModel's `geometric`, with the target in ECEF and the Earth
// rotating by GMST IAU 1982 instead of an equatorial point moving with the mean longitude).
// The satellite's state comes from the ReferenceModel that follows the target: two-body or
// secular (issue 13), from the ground's latest orbit knowledge.
#pragma once

#include <Eigen/Dense>

#include "control/reference.hpp"
#include "sim/orbit.hpp"
#include "sim/scenario.hpp"

namespace tiltops::control {

class TargetReference {
 public:
  // t_s = 0 is `epoch_unix_s` (the scenario's start).
  TargetReference(double epoch_unix_s, double lat_rad, double lon_rad);
  // The reference at t_s for the satellite at `s` (ECI of date as the ephemeris gives it).
  Attitude321 At(double t_s, const sim::CartesianState& s) const;

 private:
  double epoch_unix_s_;
  Eigen::Vector3d target_ecef_;
};

}  // namespace tiltops::control
