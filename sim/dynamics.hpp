// Attitude dynamics of a pitch bias-momentum spacecraft with a pivoted wheel.
//
//   Eq. 9   H = (Ix ωx + h sin γ) b1 + Iy ωy b2 + (Iz ωz + h cos γ) b3
//   Eq. 10  dH/dt + ω × H = T
//   Eq. 11, corrected (the paper prints h sin γ, h cos γ where ḣ sin γ, ḣ cos γ belong):
//     Ix ω̇x = Tx − (Iz − Iy) ωy ωz − h ωy cos γ − ḣ sin γ − h γ̇ cos γ
//     Iy ω̇y = Ty − (Ix − Iz) ωz ωx − h (ωz sin γ − ωx cos γ)
//     Iz ω̇z = Tz − (Iy − Ix) ωx ωy + h ωy sin γ − ḣ cos γ + h γ̇ sin γ
//   Eq. 12, exactly inverted (3-2-1 from the orbit frame, which turns at +ω0 about o3):
//     φ̇ = ωy cos ψ − ωz sin ψ
//     θ̇ = (ωy sin ψ + ωz cos ψ)/cos φ − ω0
//     ψ̇ = ωx + (ωy sin ψ + ωz cos ψ) tan φ
//   Eq. 19/21 onboard pitch loop: ḣ = Kp [θ − θ_ref + Kd (θ̇ − θ̇_ref)], limited in torque
//   and in wheel momentum range.
//
// One templated implementation serves the truth simulator (double) and the ground EKF
// (Eigen::AutoDiffScalar, for its Jacobian): the physics is written once.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

namespace tiltops::sim {

// Truth state layout. The EKF uses the first seven (γ is known from telemetry).
enum StateIndex : int { kYaw = 0, kRoll, kPitch, kWx, kWy, kWz, kH, kPivot };
inline constexpr int kTruthStateSize = 8;

template <typename T>
using Vector8 = Eigen::Matrix<T, 8, 1>;
template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

// Constants of the equations of motion (built once from the scenario).
struct RigidBodyModel {
  double Ix = 0.0, Iy = 0.0, Iz = 0.0;  // kg·m²
  double omega0 = 0.0;                  // orbit-frame rate, rad/s
  // Onboard pitch loop and wheel limits.
  double Kp = 0.0, Kd = 0.0;
  double wheel_torque_max = 0.0;
  double h_min = 0.0, h_max = 0.0;
  double pivot_max = 0.0;
  bool pitch_ramp = false;  // control.pitch.profile = "ramp" (see OnboardInputs)
  // Skewed torquer dipole for polarity +1, body frame (Eq. 17): (−M sin β, M cos β, 0).
  Eigen::Vector3d dipole_Am2 = Eigen::Vector3d::Zero();
};

// Inputs held constant between integration boundaries.
struct PiecewiseInputs {
  double pivot_rate = 0.0;  // γ̇ commanded, rad/s
  int torquer_polarity = 0; // −1, 0, +1
  double pitch_ref = 0.0;   // θ_ref uplinked by the ground (ZOH), incl. any operator bias
  double pitch_ref_rate = 0.0;  // θ̇_ref
  // Truth only (sim/faults.hpp): what a fault leaves of the wheel's torque and of the
  // geomagnetic field. The ground's replay of its commands always has 1.
  double wheel_torque_factor = 1.0;
  double field_factor = 1.0;
  // Last, so that positional initializers of the fields above keep their meaning.
  double pitch_ref_t_s = 0.0;   // when pitch_ref took effect (the ramp profile's origin)
};

// The inputs the onboard processor applies at time t: with the ramp profile the pitch
// reference moves on at its uplinked rate between updates, θ_k + θ̇_k (t − t_k).
inline PiecewiseInputs OnboardInputs(const RigidBodyModel& m, PiecewiseInputs u, double t) {
  if (m.pitch_ramp) u.pitch_ref += u.pitch_ref_rate * (t - u.pitch_ref_t_s);
  return u;
}

// The sines and cosines the equations of motion take of yaw, roll and the pivot angle γ.
// A caller that evaluates several derivatives or a Jacobian at one attitude computes them
// once (the EKF: its Jacobian and first RK4 stage, and the two midpoint stages' γ); the
// arithmetic is the same as with the angles.
template <typename T>
struct AttitudeTrig {
  T sin_yaw, cos_yaw, sin_roll, cos_roll, sin_pivot, cos_pivot;
};

// sin and cos of the pivot angle γ, kept for the argument's exact bits: γ stands still
// between pivot commands (most of a day), so the truth's right-hand sides and the EKF's
// stages ask for the same angle again and again. The same bits in, the same bits out.
class PivotSinCos {
 public:
  void Of(double gamma, double& sin_gamma, double& cos_gamma) {
    const uint64_t bits = std::bit_cast<uint64_t>(gamma);
    if (!valid_ || bits != bits_) {
      sin_ = std::sin(gamma);
      cos_ = std::cos(gamma);
      bits_ = bits;
      valid_ = true;
    }
    sin_gamma = sin_;
    cos_gamma = cos_;
  }

 private:
  uint64_t bits_ = 0;
  bool valid_ = false;
  double sin_ = 0.0, cos_ = 1.0;
};

// With γ's sine and cosine already known (stages that share γ).
template <typename T>
AttitudeTrig<T> MakeAttitudeTrig(const T& yaw, const T& roll, const T& sin_pivot, const T& cos_pivot) {
  using std::cos;
  using std::sin;
  return {sin(yaw), cos(yaw), sin(roll), cos(roll), sin_pivot, cos_pivot};
}

template <typename T>
AttitudeTrig<T> MakeAttitudeTrig(const T& yaw, const T& roll, const T& pivot) {
  using std::cos;
  using std::sin;
  return MakeAttitudeTrig<T>(yaw, roll, sin(pivot), cos(pivot));
}

// Euler-angle rates from body rates (Eq. 12 inverted exactly), given sin and cos of ψ, φ.
template <typename T>
Vector3<T> CalcEulerRates(const T& sin_yaw, const T& cos_yaw, const T& sin_roll, const T& cos_roll,
                          const Vector3<T>& w, double omega0) {
  const T q = w(1) * sin_yaw + w(2) * cos_yaw;  // Ω cos φ, Ω = θ̇ + ω0
  Vector3<T> rates;
  rates(0) = w(0) + q * sin_roll / cos_roll;    // ψ̇
  rates(1) = w(1) * cos_yaw - w(2) * sin_yaw;   // φ̇
  rates(2) = q / cos_roll - omega0;             // θ̇
  return rates;
}

template <typename T>
Vector3<T> CalcEulerRates(const T& yaw, const T& roll, const Vector3<T>& w, double omega0) {
  using std::cos;
  using std::sin;
  return CalcEulerRates<T>(sin(yaw), cos(yaw), sin(roll), cos(roll), w, omega0);
}

// Body rates from Euler angles and rates (Eq. 12).
template <typename T>
Vector3<T> CalcBodyRates(const T& yaw, const T& roll, const T& yaw_rate, const T& roll_rate,
                         const T& pitch_rate, double omega0) {
  using std::cos;
  using std::sin;
  const T omega = pitch_rate + omega0;
  Vector3<T> w;
  w(0) = -omega * sin(roll) + yaw_rate;
  w(1) = omega * sin(yaw) * cos(roll) + roll_rate * cos(yaw);
  w(2) = omega * cos(yaw) * cos(roll) - roll_rate * sin(yaw);
  return w;
}

// Onboard pitch law (Eq. 21) with the wheel's torque limit and momentum range.
template <typename T>
T CalcWheelTorque(const RigidBodyModel& m, const T& pitch, const T& pitch_rate, const T& h,
                  const PiecewiseInputs& u) {
  T hdot = m.Kp * ((pitch - u.pitch_ref) + m.Kd * (pitch_rate - u.pitch_ref_rate));
  if (hdot > m.wheel_torque_max) hdot = T(m.wheel_torque_max);
  if (hdot < -m.wheel_torque_max) hdot = T(-m.wheel_torque_max);
  if ((h >= m.h_max && hdot > 0.0) || (h <= m.h_min && hdot < 0.0)) hdot = T(0.0);
  if (u.wheel_torque_factor != 1.0) hdot *= u.wheel_torque_factor;
  return hdot;
}

// Pivot rate after the mechanical stop: the pivot cannot be driven past ±pivot_max.
inline double CalcPivotRate(const RigidBodyModel& m, double pivot, double commanded_rate) {
  if ((pivot >= m.pivot_max && commanded_rate > 0.0) ||
      (pivot <= -m.pivot_max && commanded_rate < 0.0)) {
    return 0.0;
  }
  return commanded_rate;
}

// Body-axis angular acceleration, corrected Eq. 11, given sin γ and cos γ.
template <typename T>
Vector3<T> CalcBodyAcceleration(const RigidBodyModel& m, const Vector3<T>& w, const T& h,
                                const T& hdot, const T& sg, const T& cg, const T& pivot_rate,
                                const Vector3<T>& torque) {
  Vector3<T> wdot;
  wdot(0) = (torque(0) - (m.Iz - m.Iy) * w(1) * w(2) - h * w(1) * cg - hdot * sg -
             h * pivot_rate * cg) / m.Ix;
  wdot(1) = (torque(1) - (m.Ix - m.Iz) * w(2) * w(0) - h * (w(2) * sg - w(0) * cg)) / m.Iy;
  wdot(2) = (torque(2) - (m.Iy - m.Ix) * w(0) * w(1) + h * w(1) * sg - hdot * cg +
             h * pivot_rate * sg) / m.Iz;
  return wdot;
}

template <typename T>
Vector3<T> CalcBodyAcceleration(const RigidBodyModel& m, const Vector3<T>& w, const T& h,
                                const T& hdot, const T& pivot, const T& pivot_rate,
                                const Vector3<T>& torque) {
  using std::cos;
  using std::sin;
  return CalcBodyAcceleration<T>(m, w, h, hdot, sin(pivot), cos(pivot), pivot_rate, torque);
}

// Torquer torque in body axes for the paper's field model B = Bz b3 (Eqs. 15–18):
// T = p M × B = p (M cos β Bz, M sin β Bz, 0).
inline Eigen::Vector3d CalcTorquerTorque(const RigidBodyModel& m, int polarity,
                                         const Eigen::Vector3d& field_body_T) {
  return (static_cast<double>(polarity) * m.dipole_Am2).cross(field_body_T);
}

// Full state derivative [ψ̇, φ̇, θ̇, ω̇, ḣ, γ̇] for a given external torque (body axes),
// with the sines and cosines of ψ, φ and γ given (trig must be of x's ψ, φ and of the γ
// the caller means).
template <typename T>
Vector8<T> CalcStateDerivative(const RigidBodyModel& m, const Vector8<T>& x,
                               const PiecewiseInputs& u, const Vector3<T>& torque,
                               const AttitudeTrig<T>& trig, double pivot_rate) {
  const Vector3<T> w = x.template segment<3>(kWx);
  const Vector3<T> euler_rates =
      CalcEulerRates<T>(trig.sin_yaw, trig.cos_yaw, trig.sin_roll, trig.cos_roll, w, m.omega0);
  const T hdot = CalcWheelTorque<T>(m, x(kPitch), euler_rates(2), x(kH), u);
  const Vector3<T> wdot = CalcBodyAcceleration<T>(m, w, x(kH), hdot, trig.sin_pivot,
                                                  trig.cos_pivot, T(pivot_rate), torque);
  Vector8<T> xdot;
  xdot.template segment<3>(kYaw) = euler_rates;
  xdot.template segment<3>(kWx) = wdot;
  xdot(kH) = hdot;
  xdot(kPivot) = T(pivot_rate);
  return xdot;
}

// The same from the angles. γ and γ̇ are passed as plain doubles: they are known inputs,
// never differentiated.
template <typename T>
Vector8<T> CalcStateDerivative(const RigidBodyModel& m, const Vector8<T>& x,
                               const PiecewiseInputs& u, const Vector3<T>& torque,
                               double pivot, double pivot_rate) {
  return CalcStateDerivative<T>(m, x, u, torque, MakeAttitudeTrig<T>(x(kYaw), x(kRoll), T(pivot)),
                                pivot_rate);
}

// Angular momentum of the whole spacecraft in body axes (Eq. 9).
Eigen::Vector3d CalcBodyMomentum(const RigidBodyModel& m, const Vector8<double>& x);
// Rotation body -> orbit-frame components, C_ob = (R1(ψ) R2(φ) R3(θ))ᵀ.
Eigen::Matrix3d CalcOrbitFromBody(double yaw, double roll, double pitch);
// The same momentum in the inertial frame the orbit frame coincides with at t = 0
// (the orbit frame turns at ω0 about o3): conserved with no external torque.
Eigen::Vector3d CalcInertialMomentum(const RigidBodyModel& m, const Vector8<double>& x, double t);
// ½ ωᵀ I ω: conserved when ḣ = γ̇ = 0 and T = 0.
double CalcRotationalEnergy(const RigidBodyModel& m, const Vector8<double>& x);

// Eq. 14: h_g = (−Ix − Iy + Iz) ω0 + h and the nutation frequency σ = h_g / √(Ix Iy).
double CalcGyricMomentum(const RigidBodyModel& m, double h);
double CalcNutationFrequency(const RigidBodyModel& m, double h);

}  // namespace tiltops::sim
