// Geometric reference toward an Earth-fixed target (see control/target_reference.hpp).
//   x = −(M(t)ᵀ r_target − r_sat)/|·|,  z = (k − (k·x) x)/|·| with k = M(t)ᵀ ẑ the Earth's axis,
//   y = z × x;  C_bo = [x y z]ᵀ O(t);  3-2-1 angles of C_bo.
#include "control/target_reference.hpp"

#include "sim/earth.hpp"

namespace tiltops::control {

TargetReference::TargetReference(const sim::OrbitParams& orbit, double lat_rad, double lon_rad)
    : earth_(orbit.epoch_utc, orbit.epoch_unix_s, orbit.eop), target_ecef_(sim::GeodeticToEcef(lat_rad, lon_rad, 0.0)) {}

Attitude321 TargetReference::At(double t_s, const sim::CartesianState& s) const {
  const Eigen::Matrix3d inertial_from_itrs = earth_.ItrsFromInertial(t_s).transpose();
  const Eigen::Vector3d target = inertial_from_itrs * target_ecef_;
  const Eigen::Vector3d x = -(target - s.r_m).normalized();
  const Eigen::Vector3d pole = inertial_from_itrs.col(2);  // the Earth's axis (ITRS z)
  const Eigen::Vector3d z = (pole - pole.dot(x) * x).normalized();
  Eigen::Matrix3d body_in_eci;
  body_in_eci.col(0) = x;
  body_in_eci.col(1) = z.cross(x);
  body_in_eci.col(2) = z;
  return EulerFromDcm(body_in_eci.transpose() * sim::OrbitFrame(s));
}

}  // namespace tiltops::control
