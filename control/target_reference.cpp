// Geometric reference toward an Earth-fixed target (see control/target_reference.hpp).
//   x = −(R(t)ᵀ r_target − r_sat)/|·|,  z = (k − (k·x) x)/|·| with k the Earth's axis,
//   y = z × x;  C_bo = [x y z]ᵀ O(t);  3-2-1 angles of C_bo.
#include "control/target_reference.hpp"

#include "sim/earth.hpp"

namespace tiltops::control {

TargetReference::TargetReference(double epoch_unix_s, double lat_rad, double lon_rad)
    : epoch_unix_s_(epoch_unix_s), target_ecef_(sim::GeodeticToEcef(lat_rad, lon_rad, 0.0)) {}

Attitude321 TargetReference::At(double t_s, const sim::CartesianState& s) const {
  const Eigen::Vector3d target = sim::EciToEcef(epoch_unix_s_ + t_s).transpose() * target_ecef_;
  const Eigen::Vector3d x = -(target - s.r_m).normalized();
  const Eigen::Vector3d pole = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z = (pole - pole.dot(x) * x).normalized();
  Eigen::Matrix3d body_in_eci;
  body_in_eci.col(0) = x;
  body_in_eci.col(1) = z.cross(x);
  body_in_eci.col(2) = z;
  return EulerFromDcm(body_in_eci.transpose() * sim::OrbitFrame(s));
}

}  // namespace tiltops::control
