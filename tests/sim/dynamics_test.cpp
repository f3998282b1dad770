// Physical facts of the truth dynamics: conservation laws, the nutation frequency of
// Eq. 14 and the pivot pulse pair of Eqs. 25–28, on the full nonlinear model.
#include "sim/dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/koreasat_model.hpp"
#include "sim/simulator.hpp"

namespace tiltops::sim {
namespace {

Scenario FreeScenario() {
  Scenario s = testing::KoreasatScenario();
  s.control.pitch.Kp_Nm_rad = 0.0;  // no wheel torque: ḣ = 0
  s.control.pitch.Kd_s = 0.0;
  s.environment.field_Bz_T = 0.0;
  // Adams methods drift secularly by about rtol per step; 1e-13 keeps a day under 1e-9.
  s.integrator.rtol = 1e-13;
  s.integrator.atol_angle_rad = 1e-14;
  s.integrator.atol_rate_rad_s = 1e-17;
  s.integrator.atol_h_Nms = 1e-12;
  return s;
}

TEST(Dynamics, Eq12InversionIsExact) {
  const double omega0 = kEarthRate_rad_s;
  const double yaw = 0.3, roll = -0.2, yaw_rate = 1e-3, roll_rate = -2e-3, pitch_rate = 5e-4;
  const Vector3<double> w = CalcBodyRates<double>(yaw, roll, yaw_rate, roll_rate, pitch_rate, omega0);
  const Vector3<double> r = CalcEulerRates<double>(yaw, roll, w, omega0);
  EXPECT_NEAR(r(0), yaw_rate, 1e-15);
  EXPECT_NEAR(r(1), roll_rate, 1e-15);
  EXPECT_NEAR(r(2), pitch_rate, 1e-15);
}

TEST(Dynamics, TorqueFreeConservesInertialMomentumAndEnergy) {
  Scenario s = FreeScenario();
  s.initial.wx_rad_s = 2e-5;  // excite nutation
  s.initial.wy_rad_s = -1e-5;
  Simulator sim(s);
  const Eigen::Vector3d H0 = CalcInertialMomentum(sim.model(), sim.state(), 0.0);
  const double E0 = CalcRotationalEnergy(sim.model(), sim.state());
  double worst_H = 0.0, worst_E = 0.0;
  for (double t = 3600.0; t <= 86400.0; t += 3600.0) {
    sim.AdvanceTo(t);
    const Eigen::Vector3d H = CalcInertialMomentum(sim.model(), sim.state(), t);
    worst_H = std::max(worst_H, (H - H0).norm() / H0.norm());
    worst_E = std::max(worst_E, std::abs(CalcRotationalEnergy(sim.model(), sim.state()) - E0) / E0);
  }
  EXPECT_LT(worst_H, 1e-9);
  EXPECT_LT(worst_E, 1e-9);
}

TEST(Dynamics, InternalTorquesConserveInertialMomentum) {
  // The wheel (onboard pitch loop) and the pivot exchange momentum with the body only.
  Scenario s = FreeScenario();
  s.control.pitch.Kp_Nm_rad = 0.2;
  s.control.pitch.Kd_s = 60.0;
  s.initial.pitch_rad = rad(0.5);
  Simulator sim(s);
  sim.AddPivotPulse({100.0, 130.0, rad(0.05)});
  sim.AddPivotPulse({400.0, 410.0, rad(-0.08)});
  const Eigen::Vector3d H0 = CalcInertialMomentum(sim.model(), sim.state(), 0.0);
  double worst = 0.0;
  for (double t = 50.0; t <= 7200.0; t += 50.0) {
    sim.AdvanceTo(t);
    worst = std::max(worst, (CalcInertialMomentum(sim.model(), sim.state(), t) - H0).norm() / H0.norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(sim.state()(kH) - s.initial.h_Nms), 1e-4) << "the wheel did work";
}

TEST(Dynamics, NutationPeriodMatchesEq14) {
  Scenario s = FreeScenario();
  s.initial.roll_rad = 0.0;
  s.initial.pitch_rad = 0.0;
  s.initial.yaw_rad = 0.0;
  s.initial.wx_rad_s = 1e-5;
  Simulator sim(s);
  const double sigma = CalcNutationFrequency(sim.model(), s.initial.h_Nms);
  const double expected = 2.0 * kPi / sigma;
  // Upward zero crossings of the yaw rate (the orbital coupling is far slower).
  std::vector<double> crossings;
  double prev = sim.state()(kWx);
  const double dt = 0.5;
  for (double t = dt; t <= 3000.0; t += dt) {
    sim.AdvanceTo(t);
    const double cur = sim.state()(kWx);
    if (prev < 0.0 && cur >= 0.0) crossings.push_back(t - dt + dt * (-prev) / (cur - prev));
    prev = cur;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured, expected, 0.01 * expected);
  EXPECT_NEAR(measured, 220.0, 5.0) << "the paper: about 220 s for KOREASAT";
}

struct RollStats {
  double mean = 0.0, amplitude = 0.0;
};
// Mean and half peak-to-peak of roll over [t0, t1] (several nutation periods).
RollStats MeasureRoll(Simulator& sim, double t0, double t1) {
  double lo = 1e9, hi = -1e9, sum = 0.0;
  int n = 0;
  for (double t = t0; t <= t1; t += 1.0) {
    sim.AdvanceTo(t);
    const double r = sim.state()(kRoll);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    sum += r;
    ++n;
  }
  return {sum / n, 0.5 * (hi - lo)};
}

TEST(Dynamics, PivotPulsePairLeavesRollOffsetWithoutNutation) {
  Scenario s = FreeScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  Simulator sim(s);
  const double h = s.initial.h_Nms;
  const double hg = CalcGyricMomentum(sim.model(), h);
  const double sigma = CalcNutationFrequency(sim.model(), h);
  const double tau = 10.0, rate = rad(0.01), gap = kPi / sigma;
  const double t0 = 100.0;
  sim.AddPivotPulse({t0, t0 + tau, rate});
  sim.AddPivotPulse({t0 + gap, t0 + gap + tau, rate});
  // Eq. 27 with M_p = −h γ̇.
  const double expected = 2.0 * (-h * rate) * tau / hg;
  const RollStats after = MeasureRoll(sim, t0 + gap + tau + 10.0, t0 + gap + tau + 900.0);
  EXPECT_NEAR(after.mean, expected, 0.02 * std::abs(expected));
  EXPECT_LT(after.amplitude, 0.02 * std::abs(expected));
  // Eq. 28: the yaw comes back to where it was.
  EXPECT_LT(std::abs(sim.state()(kYaw)), 0.02 * std::abs(expected));
  // The pivot moved by 2 γ̇ τ and roll moved by minus that (H is conserved, h_g ≈ h).
  EXPECT_NEAR(sim.state()(kPivot), 2.0 * rate * tau, 1e-12);
}

TEST(Dynamics, SinglePivotPulseLeavesEq25Nutation) {
  Scenario s = FreeScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  Simulator sim(s);
  const double h = s.initial.h_Nms;
  const double hg = CalcGyricMomentum(sim.model(), h);
  const double tau = 10.0, rate = rad(0.01);
  sim.AddPivotPulse({100.0, 100.0 + tau, rate});
  // Eq. 25: φ = φc + (Mp τ/hg)(1 − cos σt): mean and amplitude both Mp τ/hg.
  const double expected = -h * rate * tau / hg;
  const RollStats after = MeasureRoll(sim, 200.0, 200.0 + 4 * 220.0);
  EXPECT_NEAR(after.amplitude, std::abs(expected), 0.03 * std::abs(expected));
  EXPECT_NEAR(after.mean, expected, 0.03 * std::abs(expected));
}

TEST(Dynamics, TorquerPolarityPlusTurnsYawNegativeAndRollPositive) {
  // Eq. 18: T = p (M cos β Bz, M sin β Bz, 0). A torque about y tilts H toward +y, so
  // the body z follows and yaw (z·o2 = −ψ) decreases; a torque about x raises roll.
  Scenario s = testing::KoreasatScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  Simulator sim(s);
  sim.SetTorquerPolarity(+1);
  sim.AdvanceTo(3600.0);
  const double Ty = 300.0 * std::sin(rad(60.0)) * 104.52e-9;
  // Over an hour (ω0 t ≈ 0.26) the first-order drift is −Ty t / h.
  const double expected_yaw = -Ty * 3600.0 / s.initial.h_Nms;
  EXPECT_LT(sim.state()(kYaw), 0.0);
  EXPECT_NEAR(sim.state()(kYaw), expected_yaw, 0.2 * std::abs(expected_yaw));
  EXPECT_GT(sim.state()(kRoll), 0.0);
}

}  // namespace
}  // namespace tiltops::sim
