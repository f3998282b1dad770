// Space environment acting on the spacecraft: the geomagnetic field the torquer works
// against (Eqs. 15–18) and optional disturbance torques.
//   kConstantPitchField (the paper, Eq. 16): B = Bz b3 in body axes.
//   kTiltedDipole: a dipole of strength Bz at the station, its axis fixed in the Earth
//     (ITRS), tilted from the Earth's axis by dipole_tilt toward the slot's meridian; the
//     satellite's two-body orbit and the Earth's orientation (sim/earth_orientation) put it
//     in the orbit frame (the inclination makes it wobble there once a day), the attitude
//     in body axes.
//   Gravity gradient: T = 3 ω0² (ô1 × I ô1), ô1 the zenith in body axes.
//   Solar pressure: a fixed centre-of-pressure offset under the Sun (sim/sun_moon, EME2000,
//     TT from sim/earth_orientation), modelled as a torque of fixed size along the Sun's
//     azimuth in the orbit plane (it turns once a day in the orbit frame).
#pragma once

#include <optional>

#include <Eigen/Dense>

#include "sim/dynamics.hpp"
#include "sim/ephemeris.hpp"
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
  // The orbit frame's axes (columns: zenith, along track, normal) in the inertial frame.
  Eigen::Matrix3d OrbitAxes(double t) const;

  RigidBodyModel model_;
  EnvironmentParams params_;
  std::optional<Ephemeris> ephemeris_;  // only for the models that need the orbit
  Eigen::Vector3d dipole_itrs_ = -Eigen::Vector3d::UnitZ();  // m̂, south pointing
  bool body_fixed_ = true;
};

}  // namespace tiltops::sim
