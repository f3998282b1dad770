// Ground extended Kalman filter (paper Eqs. 33–36).
//   x = [ψ, φ, θ, ωx, ωy, ωz, h]ᵀ        (Eq. 34; SI: rad, rad/s, N·m·s)
//   ẋ = f(t, x) + ξ                        (Eq. 33: the truth's own equations of motion,
//                                           sim/dynamics.hpp, with the commanded inputs)
//   y = [θ, φ, h]ᵀ + η                     (Eq. 35, every telemetry frame)
//   x̂(+) = x̂(−) + L (y − h(x̂(−)))          (Eq. 36)
// Q and R are the paper's; Q is per telemetry step (2 s), the h terms converted from the
// printed (in·lbf·s)² to (N·m·s)². The pivot angle γ is not estimated: it is telemetered
// and its rate is commanded, so the filter replays the actuator timeline.
// Propagation: RK4 on each piece between input edges; covariance with the transition
// matrix Φ = exp(F Δt) to second order, F = ∂f/∂x written out analytically (checked
// against forward-mode automatic differentiation of the same templated dynamics).
#pragma once

#include <Eigen/Dense>

#include <utility>
#include <vector>

#include "sim/actuators.hpp"
#include "sim/dynamics.hpp"
#include "sim/environment.hpp"
#include "sim/scenario.hpp"
#include "sim/telemetry.hpp"

namespace tiltops::control {

inline constexpr int kEkfStateSize = 7;
using EkfVector = Eigen::Matrix<double, kEkfStateSize, 1>;
using EkfMatrix = Eigen::Matrix<double, kEkfStateSize, kEkfStateSize>;

class Ekf {
 public:
  Ekf(const sim::Scenario& scenario, const sim::RigidBodyModel& model,
      const sim::Environment& environment);

  // Propagate to t with the commanded inputs of `timeline` (γ from the last frame).
  void Predict(double t, const sim::ActuatorTimeline& timeline);
  // Measurement update with [θ, φ, h] (Eq. 35).
  void Update(const Eigen::Vector3d& z);
  // Without the Earth sensor (its roll and pitch NaN: a dropout, or masked), the wheel momentum alone.
  void UpdateWheelOnly(double h_meas_Nms);
  // Predict to the frame's time, then update with its measurements and pivot angle; h
  // alone when the frame has no roll/pitch or the Earth sensor is masked at its time.
  void ProcessFrame(const sim::TelemetryFrame& frame, const sim::ActuatorTimeline& timeline);
  // Frames with t in [from, to) update h only: a Sun or Moon intrusion predicted there
  // would pull the attitude by a spike that is not the Earth (issue 11, sensor_intrusion).
  void MaskEarthSensor(double from, double to);
  bool EarthSensorMasked(double t) const;
  const std::vector<std::pair<double, double>>& earth_sensor_masks() const { return masks_; }

  double time() const { return t_; }
  const EkfVector& x() const { return x_; }
  const EkfMatrix& P() const { return P_; }
  double sigma(int i) const { return std::sqrt(P_(i, i)); }
  const Eigen::Vector3d& innovation() const { return innovation_; }
  // Normalized innovation squared of the last update (χ² with 3 degrees of freedom).
  double nis() const { return nis_; }

  // The state derivative the filter propagates and its Jacobian (exposed for tests).
  EkfVector CalcDerivative(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const;
  // F = ∂f/∂x written out (the propagation's); CalcJacobianAd is the same by forward-mode
  // automatic differentiation of the templated dynamics (the test oracle).
  EkfMatrix CalcJacobian(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const;
  EkfMatrix CalcJacobianAd(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const;

 private:
  void PropagatePiece(double dt, const sim::PiecewiseInputs& u);
  EkfVector CalcDerivative(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot,
                           const sim::AttitudeTrig<double>& trig) const;
  EkfMatrix CalcJacobian(const EkfVector& x, const sim::PiecewiseInputs& u,
                         const sim::AttitudeTrig<double>& trig) const;

  sim::RigidBodyModel model_;
  const sim::Environment* environment_;
  double telemetry_period_;
  EkfVector x_;
  EkfMatrix P_;
  EkfMatrix Q_;
  Eigen::Matrix3d R_;
  double t_ = 0.0;
  double pivot_ = 0.0;
  sim::PivotSinCos pivot_trig_;  // γ's sine and cosine for the propagation's stages
  Eigen::Vector3d innovation_ = Eigen::Vector3d::Zero();
  double nis_ = 0.0;
  std::vector<std::pair<double, double>> masks_;
};

}  // namespace tiltops::control
