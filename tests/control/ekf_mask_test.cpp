// The filter's h-only update (an Earth sensor masked over a predicted intrusion, or without
// data) against the general Kalman update written out with dense matrices, H = e_hᵀ.
#include "control/ekf.hpp"

#include <gtest/gtest.h>

#include "sim/koreasat_model.hpp"
#include "test_helpers.hpp"

namespace tiltops::control {
namespace {

TEST(EkfMask, WheelOnlyUpdateIsTheKalmanUpdateWithHEqualToEh) {
  const sim::Scenario s = testing::KoreasatScenario();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  Ekf ekf(s, m, env);
  sim::ActuatorTimeline timeline;
  ekf.Predict(20.0, timeline);  // some covariance with cross terms
  const EkfVector x0 = ekf.x();
  const EkfMatrix P0 = ekf.P();
  const double r_h = s.estimator.R_diag[2];
  const double z = x0(sim::kH) + 0.3;

  Eigen::Matrix<double, 1, kEkfStateSize> H = Eigen::Matrix<double, 1, kEkfStateSize>::Zero();
  H(0, sim::kH) = 1.0;
  const double S = (H * P0 * H.transpose())(0, 0) + r_h;
  const EkfVector L = P0 * H.transpose() / S;
  const EkfVector x1 = x0 + L * (z - x0(sim::kH));
  const EkfMatrix IKH = EkfMatrix::Identity() - L * H;
  const EkfMatrix P1 = IKH * P0 * IKH.transpose() + r_h * L * L.transpose();

  ekf.UpdateWheelOnly(z);
  EXPECT_EIGEN_NEAR(ekf.x(), x1, 1e-12 * x1.norm());
  EXPECT_EIGEN_NEAR(ekf.P(), P1, 1e-12 * P1.norm());
}

TEST(EkfMask, MaskedFramesLeaveTheAttitudeToThePrediction) {
  const sim::Scenario s = testing::KoreasatScenario();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  Ekf masked(s, m, env), plain(s, m, env);
  masked.MaskEarthSensor(0.0, 100.0);
  sim::ActuatorTimeline timeline;
  Ekf predicted(s, m, env);
  predicted.Predict(2.0, timeline);
  sim::TelemetryFrame f;
  f.t_s = 2.0;
  f.roll_meas_rad = 0.01;  // a spike: the plain filter moves toward it, the masked one does not
  f.pitch_meas_rad = 0.0;
  f.h_meas_Nms = predicted.x()(sim::kH);  // no h innovation
  plain.ProcessFrame(f, timeline);
  masked.ProcessFrame(f, timeline);
  EXPECT_GT(plain.x()(sim::kRoll), predicted.x()(sim::kRoll) + 1e-6);
  EXPECT_NEAR(masked.x()(sim::kRoll), predicted.x()(sim::kRoll), 1e-9);
  EXPECT_GE(masked.sigma(sim::kRoll), plain.sigma(sim::kRoll));
}

}  // namespace
}  // namespace tiltops::control
