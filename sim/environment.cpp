#include "sim/environment.hpp"

#include <cmath>

#include "sim/orbit.hpp"

namespace tiltops::sim {

Environment::Environment(const Scenario& scenario, const RigidBodyModel& model)
    : model_(model), params_(scenario.environment), inclination_(scenario.orbit.elements.i_rad) {
  u0_ = NodeTimeEq8(scenario.orbit.elements, model.omega0) * model.omega0;
  body_fixed_ = params_.magnetic_model == MagneticModel::kConstantPitchField &&
                !params_.gravity_gradient && !params_.solar_pressure;
}

Eigen::Vector3d Environment::FieldBody(double t, const Vector8<double>& x) const {
  if (params_.magnetic_model == MagneticModel::kConstantPitchField) {
    return {0.0, 0.0, params_.field_Bz_T};
  }
  // Dipole field at the zenith ô1 = r̂: B = B0 [3 (m̂·r̂) r̂ − m̂], with m̂ the (south
  // pointing) dipole axis; at i = δ = 0 this is B0 along the orbit normal, Eq. 16.
  const double u = u0_ + model_.omega0 * t;
  const Eigen::Vector3d pole(std::sin(inclination_) * std::sin(u),
                             std::sin(inclination_) * std::cos(u), std::cos(inclination_));
  const double d = params_.dipole_tilt_rad;
  const Eigen::Vector3d m_hat = -(std::cos(d) * pole + std::sin(d) * Eigen::Vector3d::UnitX());
  const Eigen::Vector3d r_hat = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d B_orbit = params_.field_Bz_T * (3.0 * m_hat.dot(r_hat) * r_hat - m_hat);
  return CalcOrbitFromBody(x(kYaw), x(kRoll), x(kPitch)).transpose() * B_orbit;
}

Eigen::Vector3d Environment::Torque(double t, const Vector8<double>& x, int polarity, double field_factor) const {
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  if (polarity != 0) torque += CalcTorquerTorque(model_, polarity, field_factor * FieldBody(t, x));
  if (params_.gravity_gradient || params_.solar_pressure) {
    const Eigen::Matrix3d C_bo = CalcOrbitFromBody(x(kYaw), x(kRoll), x(kPitch)).transpose();
    if (params_.gravity_gradient) {
      const Eigen::Vector3d zenith = C_bo.col(0);
      const Eigen::Vector3d I_zenith(model_.Ix * zenith(0), model_.Iy * zenith(1),
                                     model_.Iz * zenith(2));
      torque += 3.0 * model_.omega0 * model_.omega0 * zenith.cross(I_zenith);
    }
    if (params_.solar_pressure) {
      const double a = -model_.omega0 * t;
      torque += C_bo * (params_.solar_torque_Nm * Eigen::Vector3d(std::cos(a), std::sin(a), 0.2));
    }
  }
  return torque;
}

}  // namespace tiltops::sim
