// The environment models: the paper's field (Eqs. 15–18), the tilted dipole, gravity gradient.
#include "sim/environment.hpp"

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
  EXPECT_EIGEN_NEAR(env.FieldBody(1234.0, x), Eigen::Vector3d(0, 0, 104.52e-9), 1e-20);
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
