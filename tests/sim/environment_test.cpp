// The environment models: the paper's field (Eqs. 15–18), the tilted dipole, gravity gradient.
#include "sim/environment.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "sim/koreasat_model.hpp"
#include "sim/simulator.hpp"
#include "test_helpers.hpp"

namespace tiltops::sim {
namespace {

TEST(Environment, TorquerTorqueIsEq18) {
  const Scenario s = testing::KoreasatScenario();
  const RigidBodyModel m = MakeRigidBodyModel(s);
  const Environment env(s, m);
  const Vector8<double> x = MakeInitialState(s, m);
  const double M = 300.0, beta = rad(60.0), Bz = 104.52e-9;
  // T = M × B = (M cos β Bz, M sin β Bz, 0), no pitch component.
  EXPECT_EIGEN_NEAR(env.Torque(0.0, x, 1), Eigen::Vector3d(M * std::cos(beta) * Bz, M * std::sin(beta) * Bz, 0.0), 1e-18);
  EXPECT_EIGEN_NEAR(env.Torque(0.0, x, -1), -env.Torque(0.0, x, 1), 1e-18);
  EXPECT_EIGEN_NEAR(env.Torque(0.0, x, 0), Eigen::Vector3d::Zero(), 0.0);
  EXPECT_TRUE(env.body_fixed());
}

TEST(Environment, TiltedDipoleReducesToThePaperFieldWithoutTiltOrInclination) {
  Scenario s = testing::KoreasatScenario();
  s.environment.magnetic_model = MagneticModel::kTiltedDipole;
  s.environment.dipole_tilt_rad = 0.0;
  s.orbit.elements.i_rad = 0.0;
  const RigidBodyModel m = MakeRigidBodyModel(s);
  const Environment env(s, m);
  Vector8<double> x = Vector8<double>::Zero();
  // To the Earth's axis of date (the CIP) vs the epoch's mean pole the orbit is given about:
  // nutation, ≤ 20″ = 1e-4 rad (17″ here).
  EXPECT_EIGEN_NEAR(env.FieldBody(1234.0, x), Eigen::Vector3d(0, 0, 104.52e-9), 104.52e-9 * 1e-4);
  // With inclination the station moves to latitude ±i once a day: the dipole field then
  // has a radial part 2 B0 sin(lat) and an along-track part B0 sin i cos u.
  s.orbit.elements.i_rad = rad(2.0);
  const Environment inclined(s, m);
  double max_radial = 0.0, max_along = 0.0;
  for (double t = 0; t < 86400; t += 300) {
    const Eigen::Vector3d B = inclined.FieldBody(t, x);
    max_radial = std::max(max_radial, std::abs(B(0)));
    max_along = std::max(max_along, std::abs(B(1)));
  }
  EXPECT_NEAR(max_radial / 104.52e-9, 2.0 * std::sin(rad(2.0)), 0.01 * std::sin(rad(2.0)));
  EXPECT_NEAR(max_along / 104.52e-9, std::sin(rad(2.0)), 0.01 * std::sin(rad(2.0)));
  EXPECT_FALSE(inclined.body_fixed());
}

// Issue 27: the dipole is fixed in the ITRS (tilted toward the slot's meridian) and the Sun
// is the ephemeris's. Against the models they replace (the tilt along the satellite's zenith,
// the Sun's azimuth −ω0 t from the zenith at the epoch), over the first day of the paper's case.
TEST(Environment, EarthFixedDipoleAndTheSunAgainstTheOrbitFrameModels) {
  Scenario s = testing::KoreasatScenario();
  s.environment.magnetic_model = MagneticModel::kTiltedDipole;
  s.environment.dipole_tilt_rad = rad(11.5);
  s.environment.solar_pressure = true;
  s.environment.solar_torque_Nm = 5e-6;
  const RigidBodyModel m = MakeRigidBodyModel(s);
  const Environment env(s, m);
  const Vector8<double> x = Vector8<double>::Zero();
  const double i = s.orbit.elements.i_rad, d = s.environment.dipole_tilt_rad;
  const double u0 = NodeTimeEq8(s.orbit.elements, m.omega0) * m.omega0;
  double worst_field = 0.0, phase0 = 0.0, worst_phase_drift = 0.0;
  for (double t = 0.0; t <= 86400.0; t += 600.0) {
    const double u = u0 + m.omega0 * t;
    const Eigen::Vector3d pole(std::sin(i) * std::sin(u), std::sin(i) * std::cos(u), std::cos(i));
    const Eigen::Vector3d m_old = -(std::cos(d) * pole + std::sin(d) * Eigen::Vector3d::UnitX());
    const Eigen::Vector3d b_old = 104.52e-9 * (3.0 * m_old.x() * Eigen::Vector3d::UnitX() - m_old);
    const Eigen::Vector3d b_new = env.FieldBody(t, x);
    worst_field = std::max(worst_field, std::atan2(b_old.cross(b_new).norm(), b_old.dot(b_new)));
    EXPECT_NEAR(b_new.norm() / b_old.norm(), 1.0, 0.02) << t;
    // Solar torque phase: the new model's in-plane angle against −ω0 t.
    const Eigen::Vector3d tq = env.Torque(t, x, 0);
    const double phase = std::remainder(std::atan2(tq.y(), tq.x()) + m.omega0 * t, 2.0 * kPi);
    if (t == 0.0) phase0 = phase;
    worst_phase_drift = std::max(worst_phase_drift, std::abs(std::remainder(phase - phase0, 2.0 * kPi)));
  }
  std::printf("[ measured ] Earth-fixed dipole vs the zenith-tilted one: field direction differs by up to %.3f deg "
              "over a day (i = 2 deg, tilt 11.5 deg); solar torque phase at the epoch %.1f deg from the old model's, "
              "drifting %.2f deg in a day\n", deg(worst_field), deg(phase0), deg(worst_phase_drift));
  EXPECT_LT(worst_field, rad(1.0));           // the same dipole, seen from a satellite that librates ±2°
  EXPECT_LT(worst_phase_drift, rad(1.5));     // the Sun moves ~1°/day against the stars
}

TEST(Environment, GravityGradientOnARolledBody) {
  // T = 3 ω0² ô1 × I ô1 (ô1 the zenith in body axes). Zero at zero attitude. The yaw axis
  // (along the vertical) has the largest inertia, so a roll is pushed further:
  // T_y = +3 ω0² (Ix − Iz) sin φ cos φ. The wheel's momentum is what keeps the attitude.
  Scenario s = testing::KoreasatScenario();
  s.environment.gravity_gradient = true;
  s.environment.field_Bz_T = 0.0;
  const RigidBodyModel m = MakeRigidBodyModel(s);
  const Environment env(s, m);
  Vector8<double> x = Vector8<double>::Zero();
  EXPECT_LT(env.Torque(0.0, x, 0).norm(), 1e-20);
  const double phi = rad(1.0);
  x(kRoll) = phi;
  const Eigen::Vector3d T = env.Torque(0.0, x, 0);
  const double w2 = m.omega0 * m.omega0;
  EXPECT_NEAR(T(1), 3.0 * w2 * (m.Ix - m.Iz) * std::sin(phi) * std::cos(phi), 1e-15);
  EXPECT_NEAR(T(0), 0.0, 1e-18);
}

}  // namespace
}  // namespace tiltops::sim
