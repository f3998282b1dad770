// Space environment acting on the spacecraft: the geomagnetic field the torquer works
// against (Eqs. 15–18) and optional disturbance torques.
//   kConstantPitchField (the paper, Eq. 16): B = Bz b3 in body axes.
//   kTiltedDipole: a dipole of strength Bz at the station, its axis tilted from the
//     Earth's axis (the orbit's inclination makes it wobble in the orbit frame once a
//     day), rotated into body axes by the attitude.
//   Gravity gradient: T = 3 ω0² (ô1 × I ô1), ô1 the zenith in body axes.
//   Solar pressure: a fixed centre-of-pressure offset under a Sun that turns once a day
//     in the orbit frame, modelled as a torque of fixed size rotating at −ω0.
#pragma once

#include <Eigen/Dense>

#include "sim/dynamics.hpp"
#include "sim/scenario.hpp"

namespace tiltops::sim {

class Environment {
 public:
  Environment(const Scenario& scenario, const RigidBodyModel& model);

  Eigen::Vector3d FieldBody(double t, const Vector8<double>& x) const;
  // Torquer torque for `polarity` plus the enabled disturbances, body axes. field_factor
  // scales the field the torquer works against (a geomagnetic disturbance, sim/faults.hpp).
  Eigen::Vector3d Torque(double t, const Vector8<double>& x, int polarity, double field_factor = 1.0) const;
  // True when the torque is independent of the attitude (the paper's case).
  bool body_fixed() const { return body_fixed_; }

 private:
  RigidBodyModel model_;
  EnvironmentParams params_;
  double inclination_ = 0.0;
  double u0_ = 0.0;  // argument of latitude at the epoch
  bool body_fixed_ = true;
};

}  // namespace tiltops::sim
