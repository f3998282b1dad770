// The ground EKF (Eqs. 33–36) on cases whose answer is known by hand.
#include "control/ekf.hpp"

#include <gtest/gtest.h>

#include <random>

#include <unsupported/Eigen/AutoDiff>

#include "sim/environment.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/simulator.hpp"
#include "test_helpers.hpp"

namespace tiltops::control {
namespace {

// With ω0 = 0, h = 0, no pitch loop and no torque, the model at rest is three
// constant-velocity axes and a random-walk wheel: F is nilpotent, Φ = I + F Δt exactly,
// and one predict/update cycle can be written out by hand.
TEST(Ekf, LinearCaseMatchesHandComputedCovariance) {
  sim::Scenario s = testing::KoreasatScenario();
  s.environment.field_Bz_T = 0.0;
  s.estimator.x0 = {0, 0, 0, 0, 0, 0, 0};
  const double pa = 1e-4, pr = 1e-8, ph = 0.2;
  s.estimator.P0_diag = {pa, pa, pa, pr, pr, pr, ph};
  const double qa = 1e-10, qr = 1e-12, qh = 1e-3;
  s.estimator.Q_diag = {qa, qa, qa, qr, qr, qr, qh};
  const double ra = 1e-6, rh = 0.05;
  s.estimator.R_diag = {ra, ra, rh};
  const sim::Environment env(s, sim::MakeRigidBodyModel(s));  // no field: no torque
  sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  m.omega0 = 0.0;
  m.Kp = 0.0;
  m.Kd = 0.0;
  m.h_min = -1.0;
  Ekf ekf(s, m, env);
  const sim::ActuatorTimeline no_inputs;
  const double dt = 2.0;
  ekf.Predict(dt, no_inputs);
  // Predicted: P⁻ = F P Fᵀ + Q with F = [[1, dt], [0, 1]] per axis.
  const double p11 = pa + dt * dt * pr + qa, p12 = dt * pr, p22 = pr + qr;
  EXPECT_NEAR(ekf.P()(sim::kYaw, sim::kYaw), p11, 1e-18);
  EXPECT_NEAR(ekf.P()(sim::kYaw, sim::kWx), p12, 1e-20);
  EXPECT_NEAR(ekf.P()(sim::kWx, sim::kWx), p22, 1e-22);
  EXPECT_NEAR(ekf.P()(sim::kH, sim::kH), ph + qh, 1e-15);
  const double z_pitch = 1e-3, z_roll = -2e-3, z_h = 0.3;
  ekf.Update(Eigen::Vector3d(z_pitch, z_roll, z_h));
  // Measured axis: K = [p11, p12]/(p11 + r); P⁺ = (I − K H) P⁻.
  const double S = p11 + ra, k1 = p11 / S, k2 = p12 / S;
  EXPECT_NEAR(ekf.P()(sim::kPitch, sim::kPitch), p11 * ra / S, 1e-18);
  EXPECT_NEAR(ekf.P()(sim::kPitch, sim::kWz), p12 * ra / S, 1e-20);
  EXPECT_NEAR(ekf.P()(sim::kWz, sim::kWz), p22 - p12 * p12 / S, 1e-22);
  EXPECT_NEAR(ekf.x()(sim::kPitch), k1 * z_pitch, 1e-15);
  EXPECT_NEAR(ekf.x()(sim::kWz), k2 * z_pitch, 1e-17);
  EXPECT_NEAR(ekf.x()(sim::kRoll), k1 * z_roll, 1e-15);
  const double Sh = ph + qh + rh;
  EXPECT_NEAR(ekf.x()(sim::kH), (ph + qh) / Sh * z_h, 1e-14);
  EXPECT_NEAR(ekf.P()(sim::kH, sim::kH), (ph + qh) * rh / Sh, 1e-15);
  // Yaw is not measured and (here) not coupled: only predicted.
  EXPECT_NEAR(ekf.P()(sim::kYaw, sim::kYaw), p11, 1e-18);
  EXPECT_EQ(ekf.x()(sim::kYaw), 0.0);
  // The innovation statistic: ν² / S summed over the three channels.
  EXPECT_NEAR(ekf.nis(), z_pitch * z_pitch / S + z_roll * z_roll / S + z_h * z_h / Sh, 1e-9);
}

TEST(Ekf, JacobianMatchesCentralDifferences) {
  const sim::Scenario s = testing::KoreasatScenario();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  const Ekf ekf(s, m, env);
  EkfVector x;
  x << 0.01, -0.02, 0.003, 2e-6, -3e-6, kEarthRate_rad_s + 1e-6, 53.5;
  sim::PiecewiseInputs u;
  u.pivot_rate = 1e-4;
  u.torquer_polarity = 1;
  u.pitch_ref = 1e-4;
  const double pivot = 0.02;
  const EkfMatrix F = ekf.CalcJacobian(x, u, pivot);
  EkfMatrix Fd;
  for (int j = 0; j < kEkfStateSize; ++j) {
    const double step = 1e-6 * std::max(1e-3, std::abs(x(j)));
    EkfVector xp = x, xm = x;
    xp(j) += step;
    xm(j) -= step;
    Fd.col(j) = (ekf.CalcDerivative(xp, u, pivot) - ekf.CalcDerivative(xm, u, pivot)) / (2.0 * step);
  }
  for (int i = 0; i < kEkfStateSize; ++i) {
    for (int j = 0; j < kEkfStateSize; ++j) {
      EXPECT_NEAR(F(i, j), Fd(i, j), 1e-6 * (std::abs(Fd(i, j)) + 1e-6)) << "F(" << i << "," << j << ")";
    }
  }
}

TEST(Ekf, SharesTheTruthEquationsOfMotion) {
  // The filter's derivative is the truth simulator's (one implementation): at the true
  // state with the same inputs they agree to rounding.
  const sim::Scenario s = testing::KoreasatScenario();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  const Ekf ekf(s, m, env);
  sim::Vector8<double> x = sim::MakeInitialState(s, m);
  x(sim::kPivot) = 0.01;
  sim::PiecewiseInputs u;
  u.torquer_polarity = -1;
  const Eigen::Vector3d torque = env.Torque(0.0, x, -1);
  const sim::Vector8<double> truth = sim::CalcStateDerivative<double>(m, x, u, torque, x(sim::kPivot), 0.0);
  const EkfVector filter = ekf.CalcDerivative(x.head<kEkfStateSize>(), u, x(sim::kPivot));
  EXPECT_EIGEN_NEAR(filter, truth.head<kEkfStateSize>(), 1e-18);
}

TEST(Ekf, AnalyticJacobianEqualsAutomaticDifferentiation) {
  // The written-out ∂f/∂x against forward-mode AD of the same templated dynamics, over
  // attitudes, rates, pivot angles and rates, torquer polarities and all wheel-loop regimes
  // (free, torque-saturated both ways, at the momentum stops).
  const sim::Scenario s = testing::KoreasatScenario();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  const Ekf ekf(s, m, env);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int saturated = 0, free = 0;
  for (int k = 0; k < 400; ++k) {
    EkfVector x;
    x << 0.05 * uni(rng), 0.05 * uni(rng), 0.02 * uni(rng), 1e-4 * uni(rng), 1e-4 * uni(rng),
        kEarthRate_rad_s + 1e-4 * uni(rng), 0.5 * (m.h_min + m.h_max) + 0.6 * (m.h_max - m.h_min) * uni(rng);
    sim::PiecewiseInputs u;
    u.pivot_rate = 1e-3 * uni(rng);
    u.torquer_polarity = k % 3 - 1;
    u.pitch_ref = 1e-3 * uni(rng);
    u.pitch_ref_rate = 1e-6 * uni(rng);
    const double pivot = 0.1 * uni(rng);
    const EkfMatrix F = ekf.CalcJacobian(x, u, pivot), F_ad = ekf.CalcJacobianAd(x, u, pivot);
    (F_ad.row(sim::kH).isZero() ? saturated : free) += 1;
    for (int i = 0; i < kEkfStateSize; ++i) {
      for (int j = 0; j < kEkfStateSize; ++j) {
        ASSERT_NEAR(F(i, j), F_ad(i, j), 1e-10 * std::max(1.0, std::abs(F_ad(i, j)))) << "F(" << i << "," << j << "), case " << k;
      }
    }
  }
  EXPECT_GT(saturated, 20);  // both regimes were exercised
  EXPECT_GT(free, 20);
}

TEST(Ekf, UpdateIsTheJosephFormAndLeavesPExactlySymmetric) {
  // Over frames of a real run (Earth sensor and wheel-only updates), each update against
  // the Joseph form written with the full H, K and matrix inverse, and P symmetric to the
  // bit and positive definite after every frame.
  const sim::Scenario s = testing::KoreasatScenario();
  sim::Simulator sim(s);
  const sim::Environment env(s, sim.model());
  Ekf ekf(s, sim.model(), env);
  Eigen::Matrix<double, 3, kEkfStateSize> H = Eigen::Matrix<double, 3, kEkfStateSize>::Zero();
  H(0, sim::kPitch) = H(1, sim::kRoll) = H(2, sim::kH) = 1.0;
  const Eigen::Matrix3d R = Eigen::Vector3d(s.estimator.R_diag.data()).asDiagonal();
  for (int k = 1; k <= 300; ++k) {
    sim.AdvanceTo(2.0 * k);
    const sim::TelemetryFrame f = sim.SampleTelemetry();
    ekf.Predict(f.t_s, sim.timeline());
    const EkfMatrix P = ekf.P();
    if (k % 7 == 0) {
      ekf.UpdateWheelOnly(f.h_meas_Nms);
    } else {
      ekf.Update(Eigen::Vector3d(f.pitch_meas_rad, f.roll_meas_rad, f.h_meas_Nms));
      const Eigen::Matrix<double, kEkfStateSize, 3> K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
      const EkfMatrix IKH = EkfMatrix::Identity() - K * H;
      const EkfMatrix expected = IKH * P * IKH.transpose() + K * R * K.transpose();
      for (int i = 0; i < kEkfStateSize; ++i) {
        for (int j = 0; j < kEkfStateSize; ++j) {
          const double scale = std::sqrt(expected(i, i) * expected(j, j));
          ASSERT_NEAR(ekf.P()(i, j), expected(i, j), 1e-9 * scale) << "P(" << i << "," << j << ") frame " << k;
        }
      }
    }
    ASSERT_TRUE(ekf.P() == ekf.P().transpose()) << "frame " << k;
    ASSERT_EQ(ekf.P().llt().info(), Eigen::Success) << "frame " << k;
  }
}

}  // namespace
}  // namespace tiltops::control
