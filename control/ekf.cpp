#include "control/ekf.hpp"

#include "control/ekf_products.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>

namespace tiltops::control {
namespace {

using Ad = Eigen::AutoDiffScalar<EkfVector>;
static_assert(std::is_same_v<EkfMatrix, Matrix7>, "the covariance products are written for 7 states");
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The seven estimated states as the truth's eight (γ appended: a known input).
template <typename T>
sim::Vector8<T> Augment(const Eigen::Matrix<T, kEkfStateSize, 1>& x, double pivot) {
  sim::Vector8<T> y;
  y.template head<kEkfStateSize>() = x;
  y(sim::kPivot) = T(pivot);
  return y;
}

// P ← (P + Pᵀ)/2, entry by entry. (Written as P = 0.5 (P + Pᵀ), Eigen reads Pᵀ while it
// writes P: the lower triangle is averaged and the upper then blends the new lower with
// the old upper, 3/4 to 1/4, which is not symmetric.)
void Symmetrize(EkfMatrix& P) {
  for (int j = 1; j < kEkfStateSize; ++j) {
    for (int i = 0; i < j; ++i) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
  }
}

}  // namespace

Ekf::Ekf(const sim::Scenario& s, const sim::RigidBodyModel& model, const sim::Environment& environment)
    : model_(model), environment_(&environment), telemetry_period_(s.sensors.telemetry_period_s) {
  for (int i = 0; i < kEkfStateSize; ++i) x_(i) = s.estimator.x0[static_cast<size_t>(i)];
  P_ = EkfVector(s.estimator.P0_diag.data()).asDiagonal();
  Q_ = EkfVector(s.estimator.Q_diag.data()).asDiagonal();
  R_ = Eigen::Vector3d(s.estimator.R_diag.data()).asDiagonal();
  pivot_ = s.initial.pivot_rad;
}

EkfVector Ekf::CalcDerivative(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const {
  return CalcDerivative(x, u, pivot, sim::MakeAttitudeTrig(x(sim::kYaw), x(sim::kRoll), pivot));
}

EkfVector Ekf::CalcDerivative(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot,
                              const sim::AttitudeTrig<double>& trig) const {
  const sim::Vector8<double> y = Augment<double>(x, pivot);
  const Eigen::Vector3d torque = environment_->Torque(t_, y, u.torquer_polarity);
  return sim::CalcStateDerivative<double>(model_, y, u, torque, trig, u.pivot_rate).head<kEkfStateSize>();
}

EkfMatrix Ekf::CalcJacobianAd(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const {
  Eigen::Matrix<Ad, kEkfStateSize, 1> xa;
  for (int i = 0; i < kEkfStateSize; ++i) xa(i) = Ad(x(i), kEkfStateSize, i);
  // The external torque (≈ 3e-5 N·m) enters as a constant: its attitude sensitivity is
  // below anything the filter can resolve.
  const Eigen::Vector3d torque = environment_->Torque(t_, Augment<double>(x, pivot), u.torquer_polarity);
  const sim::Vector8<Ad> fa = sim::CalcStateDerivative<Ad>(
      model_, Augment<Ad>(xa, pivot), u, torque.cast<Ad>(), pivot, u.pivot_rate);
  EkfMatrix F;
  for (int i = 0; i < kEkfStateSize; ++i) F.row(i) = fa(i).derivatives().transpose();
  return F;
}

EkfMatrix Ekf::CalcJacobian(const EkfVector& x, const sim::PiecewiseInputs& u, double pivot) const {
  return CalcJacobian(x, u, sim::MakeAttitudeTrig(x(sim::kYaw), x(sim::kRoll), pivot));
}

EkfMatrix Ekf::CalcJacobian(const EkfVector& x, const sim::PiecewiseInputs& u,
                            const sim::AttitudeTrig<double>& trig) const {
  // ∂f/∂x of sim::CalcStateDerivative written out (the torque held constant, as in the AD
  // oracle CalcJacobianAd, which the tests compare it with to 1e-10).
  using sim::kH;
  using sim::kPitch;
  using sim::kRoll;
  using sim::kWx;
  using sim::kWy;
  using sim::kWz;
  using sim::kYaw;
  const sim::RigidBodyModel& m = model_;
  const double wx = x(kWx), wy = x(kWy), wz = x(kWz), h = x(kH);
  const double s = trig.sin_yaw, c = trig.cos_yaw;
  const double sp = trig.sin_roll, cp = trig.cos_roll;
  const double sec = 1.0 / cp, tan = sp / cp;
  const double q = wy * s + wz * c;   // Ω cos φ
  const double roll_rate = wy * c - wz * s;
  const double pitch_rate = q * sec - m.omega0;
  EkfMatrix F = EkfMatrix::Zero();
  // Eq. 12 inverted: ψ̇ = ωx + q tan φ, φ̇ = ωy cos ψ − ωz sin ψ, θ̇ = q / cos φ − ω0.
  F(kYaw, kYaw) = roll_rate * tan;
  F(kYaw, kRoll) = q * sec * sec;
  F(kYaw, kWx) = 1.0;
  F(kYaw, kWy) = s * tan;
  F(kYaw, kWz) = c * tan;
  F(kRoll, kYaw) = -q;
  F(kRoll, kWy) = c;
  F(kRoll, kWz) = -s;
  F(kPitch, kYaw) = roll_rate * sec;
  F(kPitch, kRoll) = q * sec * tan;
  F(kPitch, kWy) = s * sec;
  F(kPitch, kWz) = c * sec;
  // Eq. 21 (unsaturated): ḣ = Kp [θ − θ_ref + Kd (θ̇ − θ̇_ref)]; saturated or at a stop it
  // is constant.
  const double hdot = m.Kp * ((x(kPitch) - u.pitch_ref) + m.Kd * (pitch_rate - u.pitch_ref_rate));
  const bool free = hdot <= m.wheel_torque_max && hdot >= -m.wheel_torque_max &&
                    !((h >= m.h_max && hdot > 0.0) || (h <= m.h_min && hdot < 0.0));
  Eigen::Matrix<double, 1, kEkfStateSize> dhdot = Eigen::Matrix<double, 1, kEkfStateSize>::Zero();
  if (free) {
    dhdot = (m.Kp * m.Kd) * F.row(kPitch);
    dhdot(kPitch) += m.Kp;
  }
  F.row(kH) = dhdot;
  // Corrected Eq. 11.
  const double sg = trig.sin_pivot, cg = trig.cos_pivot, gr = u.pivot_rate;
  F(kWx, kWy) = (-(m.Iz - m.Iy) * wz - h * cg) / m.Ix;
  F(kWx, kWz) = -(m.Iz - m.Iy) * wy / m.Ix;
  F(kWx, kH) = -(wy + gr) * cg / m.Ix;
  F.row(kWx) -= (sg / m.Ix) * dhdot;
  F(kWy, kWx) = (-(m.Ix - m.Iz) * wz + h * cg) / m.Iy;
  F(kWy, kWz) = (-(m.Ix - m.Iz) * wx - h * sg) / m.Iy;
  F(kWy, kH) = -(wz * sg - wx * cg) / m.Iy;
  F(kWz, kWx) = -(m.Iy - m.Ix) * wy / m.Iz;
  F(kWz, kWy) = (-(m.Iy - m.Ix) * wx + h * sg) / m.Iz;
  F(kWz, kH) = (wy + gr) * sg / m.Iz;
  F.row(kWz) -= (cg / m.Iz) * dhdot;
  return F;
}

void Ekf::PropagatePiece(double dt, const sim::PiecewiseInputs& commanded) {
  // γ moves linearly at the commanded rate within the piece, and not past the mechanical
  // stop (as in the truth).
  sim::PiecewiseInputs u = commanded;
  u.pivot_rate = sim::CalcPivotRate(model_, pivot_, commanded.pivot_rate);
  // Covariance first, with F at the start of the piece.
  // Φ = exp(F Δt) to second order: ‖F Δt‖ ≈ σΔt = 0.06 for the 220-s nutation, so the
  // dropped cubic term is 4e-5 of Φ per 2-s step, and every step's update corrects P.
  // F and the first RK4 stage are at the same attitude and γ: their sines and cosines once.
  const double g0 = pivot_, gr = u.pivot_rate;
  double sin_g0 = 0.0, cos_g0 = 1.0;
  pivot_trig_.Of(g0, sin_g0, cos_g0);
  const sim::AttitudeTrig<double> trig0 = sim::MakeAttitudeTrig(x_(sim::kYaw), x_(sim::kRoll), sin_g0, cos_g0);
  const EkfMatrix F = CalcJacobian(x_, sim::OnboardInputs(model_, u, t_), trig0) * dt;
  const EkfMatrix half_F = 0.5 * F;
  EkfMatrix Phi, PhiP;
  MultiplyInto(F, half_F, Phi);
  Phi += F;
  Phi.diagonal().array() += 1.0;
  MultiplyInto(Phi, P_, PhiP);
  MultiplyTransposedSymmetricInto(PhiP, Phi, P_);  // symmetric to the bit
  P_.diagonal() += Q_.diagonal() * (dt / telemetry_period_);  // Q is diagonal
  // State by classical RK4. With the ramp profile the onboard pitch reference moves within
  // the piece: each stage sees it at its own time (the step profile's is constant).
  const bool ramp = model_.pitch_ramp;
  const sim::PiecewiseInputs u_mid = ramp ? sim::OnboardInputs(model_, u, t_ + 0.5 * dt) : u;
  const sim::PiecewiseInputs u_end = ramp ? sim::OnboardInputs(model_, u, t_ + dt) : u;
  const sim::PiecewiseInputs u_start = ramp ? sim::OnboardInputs(model_, u, t_) : u;
  // The two midpoint stages share γ.
  // (With γ at rest they are all γ0's: the memo answers.)
  const double g_mid = g0 + 0.5 * dt * gr, g_end = g0 + dt * gr;
  double sin_g_mid = 0.0, cos_g_mid = 1.0, sin_g_end = 0.0, cos_g_end = 1.0;
  pivot_trig_.Of(g_mid, sin_g_mid, cos_g_mid);
  auto mid_trig = [&](const EkfVector& x) {
    return sim::MakeAttitudeTrig(x(sim::kYaw), x(sim::kRoll), sin_g_mid, cos_g_mid);
  };
  const EkfVector k1 = CalcDerivative(x_, u_start, g0, trig0);
  const EkfVector x2 = x_ + 0.5 * dt * k1;
  const EkfVector k2 = CalcDerivative(x2, u_mid, g_mid, mid_trig(x2));
  const EkfVector x3 = x_ + 0.5 * dt * k2;
  const EkfVector k3 = CalcDerivative(x3, u_mid, g_mid, mid_trig(x3));
  pivot_trig_.Of(g_end, sin_g_end, cos_g_end);
  const EkfVector x4 = x_ + dt * k3;
  const EkfVector k4 = CalcDerivative(x4, u_end, g_end,
                                      sim::MakeAttitudeTrig(x4(sim::kYaw), x4(sim::kRoll), sin_g_end, cos_g_end));
  x_ += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  pivot_ = std::clamp(g_end, -model_.pivot_max, model_.pivot_max);
  t_ += dt;
}

void Ekf::Predict(double t, const sim::ActuatorTimeline& timeline) {
  // Split at every input edge, and keep pieces no longer than one telemetry period so
  // RK4 stays far inside its accuracy for the 220-s nutation.
  while (t_ < t) {
    const double edge = timeline.NextEdgeAfter(t_);
    const double t_end = std::min({t, edge, t_ + telemetry_period_});
    const sim::PiecewiseInputs u = timeline.At(t_);
    const double t_start = t_;
    PropagatePiece(t_end - t_start, u);
    t_ = t_end;  // exactly, not t_start + dt rounded
  }
}

void Ekf::Update(const Eigen::Vector3d& z) {
  // h(x) = [θ, φ, h]: H selects three states, so P Hᵀ and H P Hᵀ are columns and entries
  // of P (P is symmetric to the bit: H P is P Hᵀ transposed).
  static constexpr int kSel[3] = {sim::kPitch, sim::kRoll, sim::kH};
  assert(P_ == P_.transpose());
  Matrix7x3 PHt;
  for (int r = 0; r < 3; ++r) PHt.col(r) = P_.col(kSel[r]);
  Eigen::Matrix3d S;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) S(r, c) = PHt(kSel[r], c);
  }
  S += R_;
  for (int r = 0; r < 3; ++r) innovation_(r) = z(r) - x_(kSel[r]);
  // S is symmetric positive definite (P is, R > 0): its inverse by cofactors.
  Eigen::Matrix3d S_inv;
  S_inv(0, 0) = S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  S_inv(0, 1) = S(0, 2) * S(1, 2) - S(0, 1) * S(2, 2);
  S_inv(0, 2) = S(0, 1) * S(1, 2) - S(0, 2) * S(1, 1);
  S_inv(1, 1) = S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2);
  S_inv(1, 2) = S(0, 1) * S(0, 2) - S(0, 0) * S(1, 2);
  S_inv(2, 2) = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1);
  const double det = S(0, 0) * S_inv(0, 0) + S(0, 1) * S_inv(0, 1) + S(0, 2) * S_inv(0, 2);
  S_inv(1, 0) = S_inv(0, 1);
  S_inv(2, 0) = S_inv(0, 2);
  S_inv(2, 1) = S_inv(1, 2);
  S_inv /= det;
  const Matrix7x3 L = PHt * S_inv;  // Kalman gain
  nis_ = innovation_.dot(S_inv * innovation_);
  x_ += L * innovation_;
  // Joseph form (I − LH) P (I − LH)ᵀ + L R Lᵀ: it keeps P symmetric positive definite with
  // the paper's tiny Q where the algebraically equal P − L S Lᵀ need not. With H a
  // selection it is two rank-3 updates: M = (I − LH) P = P − L (HP), then
  // M (I − LH)ᵀ + L R Lᵀ = M − N Lᵀ with N = M Hᵀ − L R (N is what the optimal gain leaves
  // of rounding: the correction the short form drops).
  EkfMatrix M = P_;
  SubtractRank3(L, PHt, M);  // M = P − L (HP)
  Matrix7x3 N;
  for (int r = 0; r < 3; ++r) N.col(r) = M.col(kSel[r]) - R_(r, r) * L.col(r);
  P_ = M;
  SubtractRank3(N, L, P_);  // P = M − N Lᵀ
  Symmetrize(P_);
}

void Ekf::MaskEarthSensor(double from, double to) {
  if (to > from) masks_.emplace_back(from, to);
}

bool Ekf::EarthSensorMasked(double t) const {
  return std::any_of(masks_.begin(), masks_.end(), [t](const auto& m) { return t >= m.first && t < m.second; });
}

void Ekf::ProcessFrame(const sim::TelemetryFrame& frame, const sim::ActuatorTimeline& timeline) {
  Predict(frame.t_s, timeline);
  pivot_ = frame.pivot_rad;
  const bool earth = std::isfinite(frame.roll_meas_rad) && std::isfinite(frame.pitch_meas_rad);
  if (!earth || (!masks_.empty() && EarthSensorMasked(frame.t_s))) {
    UpdateWheelOnly(frame.h_meas_Nms);
    return;
  }
  Update(Eigen::Vector3d(frame.pitch_meas_rad, frame.roll_meas_rad, frame.h_meas_Nms));
}

void Ekf::UpdateWheelOnly(double h_meas) {
  // Scalar update on h (H = e_h): L = P e_h / s, Joseph form as in Update.
  const EkfVector Ph = P_.col(sim::kH);
  const double s = Ph(sim::kH) + R_(2, 2);
  const EkfVector L = Ph / s;
  innovation_ = Eigen::Vector3d(kNaN, kNaN, h_meas - x_(sim::kH));
  x_ += L * innovation_(2);
  EkfMatrix IKH = EkfMatrix::Identity();
  IKH.col(sim::kH) -= L;
  P_ = IKH * P_ * IKH.transpose() + (R_(2, 2) * L) * L.transpose();
  Symmetrize(P_);
  nis_ = kNaN;  // no Earth sensor: the 3-measurement consistency test has nothing to test
}

}  // namespace tiltops::control
