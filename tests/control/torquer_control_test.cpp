// The yaw torquer logic (Eq. 32 and the text around it) on synthetic error signals,
// evaluated every 16 s as the ground loop does.
#include "control/torquer_control.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace tiltops::control {
namespace {

constexpr double kThreshold = 1e-3, kDelay = 110.0, kUpdate = 16.0;

// Polarity after each update from t = 0 to t_end for an error signal e(t).
std::vector<std::pair<double, int>> RunLogic(const std::function<double(double)>& e, double t_end) {
  TorquerController c(kThreshold, kDelay);
  std::vector<std::pair<double, int>> out;
  for (double t = 0.0; t <= t_end; t += kUpdate) out.emplace_back(t, c.Update(t, e(t)));
  return out;
}

double FirstTimeWith(const std::vector<std::pair<double, int>>& run, int polarity, double after = -1.0) {
  for (auto [t, p] : run) if (t > after && p == polarity) return t;
  return -1.0;
}

TEST(TorquerControl, SwitchesOnOnlyAfterTheDelayWithThePolarityOpposingTheError) {
  // Error (ψ_ref − ψ̂) steps above the threshold at t = 320 s: ψ is below its reference,
  // so the torque must raise it: polarity −1 (p = +1 drives ψ down, Eq. 18).
  const auto run = RunLogic([](double t) { return t >= 320.0 ? 3 * kThreshold : 0.0; }, 2000.0);
  const double on = FirstTimeWith(run, -1);
  EXPECT_GE(on, 320.0 + kDelay);
  EXPECT_LT(on, 320.0 + kDelay + kUpdate);
  EXPECT_EQ(FirstTimeWith(run, +1), -1.0);
}

TEST(TorquerControl, IgnoresAnExcursionShorterThanTheDelay) {
  const auto run = RunLogic([](double t) { return (t >= 320.0 && t < 400.0) ? -3 * kThreshold : 0.0; }, 2000.0);
  EXPECT_EQ(FirstTimeWith(run, +1), -1.0);
  EXPECT_EQ(FirstTimeWith(run, -1), -1.0);
}

TEST(TorquerControl, StaysOnUntilTheDelayAfterTheErrorChangesSign) {
  // On at +1 (negative error), then the error crosses zero at t = 1000 s and stays on
  // the other side, but small (inside the threshold).
  const auto run = RunLogic([](double t) { return t < 1000.0 ? -3 * kThreshold : 0.7 * kThreshold; }, 3000.0);
  const double on = FirstTimeWith(run, +1);
  ASSERT_GT(on, 0.0);
  const double off = FirstTimeWith(run, 0, on);
  EXPECT_GE(off, 1000.0 + kDelay);
  EXPECT_LT(off, 1000.0 + kDelay + kUpdate);
  // Hysteresis: the small positive error (inside the threshold) does not switch it to −1.
  EXPECT_EQ(FirstTimeWith(run, -1), -1.0);
}

TEST(TorquerControl, SwitchesOffWhenTheErrorComesBackInsideHalfTheThreshold) {
  const auto run = RunLogic([](double t) { return t < 1000.0 ? 3 * kThreshold : 0.3 * kThreshold; }, 3000.0);
  const double on = FirstTimeWith(run, -1);
  ASSERT_GT(on, 0.0);
  const double off = FirstTimeWith(run, 0, on);
  EXPECT_GE(off, 1000.0 + kDelay);
  EXPECT_LT(off, 1000.0 + kDelay + kUpdate);
}

TEST(TorquerControl, ReversesAfterSignChangeBeyondThreshold) {
  // A large error of one sign, then of the other: off after t_d, on reversed after
  // another t_d.
  const auto run = RunLogic([](double t) { return t < 1000.0 ? 3 * kThreshold : -3 * kThreshold; }, 3000.0);
  const double on_minus = FirstTimeWith(run, -1);
  const double off = FirstTimeWith(run, 0, on_minus);
  const double on_plus = FirstTimeWith(run, +1);
  EXPECT_GE(off, 1000.0 + kDelay);
  EXPECT_GE(on_plus, off + kDelay - kUpdate);
}

}  // namespace
}  // namespace tiltops::control
