#include "sim/attitude321.hpp"

#include <algorithm>
#include <cmath>

namespace tiltops::sim {

Attitude321 EulerFromDcm(const Eigen::Matrix3d& C) {
  Attitude321 a;
  a.pitch_rad = std::atan2(C(0, 1), C(0, 0));
  a.roll_rad = -std::asin(std::clamp(C(0, 2), -1.0, 1.0));
  a.yaw_rad = std::atan2(C(1, 2), C(2, 2));
  return a;
}

Eigen::Matrix3d DcmFromEuler(const Attitude321& a) {
  // R1(ψ) R2(φ) R3(θ) of the passive (frame) rotations, multiplied out: every entry is one
  // or two products, the same numbers the three-matrix product gives (the tests compare
  // them), at a third of its cost (twice a frame in the service monitor).
  const double ct = std::cos(a.pitch_rad), st = std::sin(a.pitch_rad);
  const double cp = std::cos(a.roll_rad), sp = std::sin(a.roll_rad);
  const double cy = std::cos(a.yaw_rad), sy = std::sin(a.yaw_rad);
  const double sy_sp = sy * sp, cy_sp = cy * sp;  // R1 R2's (1,0) and (2,0)
  Eigen::Matrix3d C;
  C << cp * ct, cp * st, -sp,
       sy_sp * ct - cy * st, sy_sp * st + cy * ct, sy * cp,
       cy_sp * ct + sy * st, cy_sp * st - sy * ct, cy * cp;
  return C;
}

}  // namespace tiltops::sim
