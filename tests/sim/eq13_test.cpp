// Eq. 13 is the linearisation of the nonlinear model the truth and the EKF fly (Eqs. 11–12),
// and the paper prints it with two terms wrong. Linearising sim::CalcStateDerivative about
// the nominal state (zero attitude, orbit-frame rate, nominal h, γ = 0, ḣ = 0) gives each
// coefficient of the corrected rows:
//   yaw (x) row:  Ix ψ̈ + [(Iz − Iy)ω0² + ω0 h] ψ + h_g φ̇ + ḣ γ + h γ̇ = Tx   (printed: h_g φ)
//   roll (y) row: Iy φ̈ + [(Iz − Ix)ω0² + ω0 h] φ − h_g ψ̇ + h ω0 γ = Ty      (printed: no h ω0 γ)
// docs/physics.md and docs/design.md, "Eq. 13", say the same.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "sim/dynamics.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::sim {
namespace {

struct Eq13Model {
  Eq13Model() {
    const Scenario s = testing::KoreasatScenario();
    m.Ix = s.spacecraft.Ix;
    m.Iy = s.spacecraft.Iy;
    m.Iz = s.spacecraft.Iz;
    m.omega0 = kEarthRate_rad_s;
    m.h_min = 0.0;
    m.h_max = 2.0 * s.spacecraft.h_nominal_Nms;  // Kp = Kd = 0: ḣ = 0, no wheel stop
    h = s.spacecraft.h_nominal_Nms;
  }
  // ψ̈, φ̈, θ̈ of the nonlinear model at Euler angles, Euler rates and pivot angle γ: the
  // body rates from Eq. 12, ẋ from Eq. 11, and d/dt of Eq. 12 inverted along ẋ.
  std::array<double, 3> Accel(const std::array<double, 3>& angle, const std::array<double, 3>& rate,
                              double gamma) const {
    Vector8<double> x;
    x(kYaw) = angle[0];
    x(kRoll) = angle[1];
    x(kPitch) = angle[2];
    x.segment<3>(kWx) = CalcBodyRates<double>(angle[0], angle[1], rate[0], rate[1], rate[2], m.omega0);
    x(kH) = h;
    x(kPivot) = gamma;
    const Vector8<double> xdot =
        CalcStateDerivative<double>(m, x, PiecewiseInputs{}, Vector3<double>::Zero(), gamma, 0.0);
    auto euler_rates = [&](double dt) {
      const Vector8<double> y = x + dt * xdot;
      const Vector3<double> w = y.segment<3>(kWx);
      return CalcEulerRates<double>(y(kYaw), y(kRoll), w, m.omega0);
    };
    const double dt = 1e-2;
    const Vector3<double> a = (euler_rates(dt) - euler_rates(-dt)) / (2.0 * dt);
    return {a(0), a(1), a(2)};
  }
  RigidBodyModel m;
  double h = 0.0;
};

enum Var { kPsi, kPhi, kPsiDot, kPhiDot, kGamma };

// ∂(I ψ̈)/∂v (row 0, yaw) and ∂(I φ̈)/∂v (row 1, roll) by central differences.
double Coefficient(const Eq13Model& e, int row, Var v) {
  const double eps = (v == kPsiDot || v == kPhiDot) ? 1e-6 : 1e-4;
  auto at = [&](double d) {
    std::array<double, 3> angle{0.0, 0.0, 0.0}, rate{0.0, 0.0, 0.0};
    double gamma = 0.0;
    if (v == kPsi) angle[0] = d;
    if (v == kPhi) angle[1] = d;
    if (v == kPsiDot) rate[0] = d;
    if (v == kPhiDot) rate[1] = d;
    if (v == kGamma) gamma = d;
    return e.Accel(angle, rate, gamma)[static_cast<size_t>(row)];
  };
  const double inertia = row == 0 ? e.m.Ix : e.m.Iy;
  // Eq. 13 has the terms on the left: the coefficient there is −∂(I q̈)/∂v.
  return -inertia * (at(eps) - at(-eps)) / (2.0 * eps);
}

TEST(Eq13, YawRowCouplesTheRollRateNotTheRollAngle) {
  const Eq13Model e;
  const double w0 = e.m.omega0, hg = CalcGyricMomentum(e.m, e.h);
  EXPECT_NEAR(Coefficient(e, 0, kPhiDot), hg, 1e-6 * hg);                    // + h_g φ̇
  EXPECT_NEAR(Coefficient(e, 0, kPhi), 0.0, 1e-6 * hg * w0);                  // not h_g φ
  EXPECT_NEAR(Coefficient(e, 0, kPsi), (e.m.Iz - e.m.Iy) * w0 * w0 + w0 * e.h, 1e-6 * hg * w0);
  EXPECT_NEAR(Coefficient(e, 0, kGamma), 0.0, 1e-6 * e.h * w0);             // no h ω0 γ here
}

TEST(Eq13, TheMissingPivotAngleTermIsInTheRollRow) {
  const Eq13Model e;
  const double w0 = e.m.omega0, hg = CalcGyricMomentum(e.m, e.h);
  EXPECT_NEAR(Coefficient(e, 1, kGamma), e.h * w0, 1e-6 * e.h * w0);        // + h ω0 γ
  EXPECT_NEAR(Coefficient(e, 1, kPsiDot), -hg, 1e-6 * hg);                   // − h_g ψ̇
  EXPECT_NEAR(Coefficient(e, 1, kPhi), (e.m.Iz - e.m.Ix) * w0 * w0 + w0 * e.h, 1e-6 * hg * w0);
  EXPECT_NEAR(Coefficient(e, 1, kPsi), 0.0, 1e-6 * hg * w0);
}

}  // namespace
}  // namespace tiltops::sim
