#include "sim/environment.hpp"

#include <cmath>

#include "sim/orbit.hpp"
#include "sim/sun_moon.hpp"

namespace tiltops::sim {

Environment::Environment(const Scenario& scenario, const RigidBodyModel& model)
    : model_(model), params_(scenario.environment) {
  body_fixed_ = params_.magnetic_model == MagneticModel::kConstantPitchField &&
                !params_.gravity_gradient && !params_.solar_pressure;
  if (params_.magnetic_model == MagneticModel::kTiltedDipole || params_.solar_pressure) ephemeris_.emplace(scenario.orbit);
  if (params_.magnetic_model == MagneticModel::kTiltedDipole) {
    const double slot = std::isfinite(scenario.orbit.slot_lon_rad) ? scenario.orbit.slot_lon_rad
                                                                   : ephemeris_->MeanLongitudeRad(0.0);
    const double d = params_.dipole_tilt_rad;
    dipole_itrs_ = -Eigen::Vector3d(std::sin(d) * std::cos(slot), std::sin(d) * std::sin(slot), std::cos(d));
  }
}

Eigen::Matrix3d Environment::OrbitAxes(double t) const { return OrbitFrame(ephemeris_->EciAt(t)); }

Eigen::Vector3d Environment::FieldBody(double t, const Vector8<double>& x) const {
  if (params_.magnetic_model == MagneticModel::kConstantPitchField) {
    return {0.0, 0.0, params_.field_Bz_T};
  }
  // Dipole field at the zenith ô1 = r̂: B = B0 [3 (m̂·r̂) r̂ − m̂], m̂ the (south pointing)
  // Earth-fixed dipole axis in the orbit frame; at i = δ = 0 this is B0 along the orbit
  // normal, Eq. 16.
  const Eigen::Vector3d m_hat = (ephemeris_->ItrsFromInertial(t) * OrbitAxes(t)).transpose() * dipole_itrs_;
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
      // The Sun's azimuth in the orbit plane (zenith = 0, along track = 90°).
      const Eigen::Vector3d sun = OrbitAxes(t).transpose() * ephemeris_->earth().InertialFromEme2000() *
                                  SunPositionEme2000(ephemeris_->earth().tt_s(t));
      const double a = std::atan2(sun.y(), sun.x());
      torque += C_bo * (params_.solar_torque_Nm * Eigen::Vector3d(std::cos(a), std::sin(a), 0.2));
    }
  }
  return torque;
}

}  // namespace tiltops::sim
