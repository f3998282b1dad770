#include "sim/dynamics.hpp"

namespace tiltops::sim {

Eigen::Vector3d CalcBodyMomentum(const RigidBodyModel& m, const Vector8<double>& x) {
  return {m.Ix * x(kWx) + x(kH) * std::sin(x(kPivot)), m.Iy * x(kWy),
          m.Iz * x(kWz) + x(kH) * std::cos(x(kPivot))};
}

Eigen::Matrix3d CalcOrbitFromBody(double yaw, double roll, double pitch) {
  // C_bo = R1(ψ) R2(φ) R3(θ) with passive rotations; its transpose maps body -> orbit.
  const Eigen::Matrix3d C_bo = (Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  return C_bo.transpose();
}

Eigen::Vector3d CalcInertialMomentum(const RigidBodyModel& m, const Vector8<double>& x, double t) {
  const Eigen::Matrix3d C_io = Eigen::AngleAxisd(m.omega0 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return C_io * CalcOrbitFromBody(x(kYaw), x(kRoll), x(kPitch)) * CalcBodyMomentum(m, x);
}

double CalcRotationalEnergy(const RigidBodyModel& m, const Vector8<double>& x) {
  return 0.5 * (m.Ix * x(kWx) * x(kWx) + m.Iy * x(kWy) * x(kWy) + m.Iz * x(kWz) * x(kWz));
}

double CalcGyricMomentum(const RigidBodyModel& m, double h) {
  return (-m.Ix - m.Iy + m.Iz) * m.omega0 + h;
}

double CalcNutationFrequency(const RigidBodyModel& m, double h) {
  return CalcGyricMomentum(m, h) / std::sqrt(m.Ix * m.Iy);
}

}  // namespace tiltops::sim
