// Actuator limits and the actuator timeline: what the truth simulator lets the commands do.
#include "sim/actuators.hpp"

#include <gtest/gtest.h>

#include "sim/koreasat_model.hpp"
#include "sim/simulator.hpp"

namespace tiltops::sim {
namespace {

TEST(ActuatorTimeline, PiecewiseInputsAndEdges) {
  ActuatorTimeline tl;
  tl.SetTorquer(10.0, 1);
  tl.SetPitchReference(20.0, 1e-4, 1e-8);
  tl.AddPivotPulse({30.0, 40.0, 1e-3});
  tl.AddPivotPulse({140.0, 150.0, 1e-3});
  EXPECT_EQ(tl.At(5.0).torquer_polarity, 0);
  EXPECT_EQ(tl.At(10.0).torquer_polarity, 1);
  EXPECT_EQ(tl.At(25.0).pitch_ref, 1e-4);
  EXPECT_EQ(tl.At(35.0).pivot_rate, 1e-3);
  EXPECT_EQ(tl.At(40.0).pivot_rate, 0.0);
  EXPECT_EQ(tl.NextEdgeAfter(0.0), 10.0);
  EXPECT_EQ(tl.NextEdgeAfter(10.0), 20.0);
  EXPECT_EQ(tl.NextEdgeAfter(30.0), 40.0);
  EXPECT_EQ(tl.NextEdgeAfter(150.0), kNever);
  EXPECT_NEAR(tl.RemainingPivotChange(35.0), 5e-3 + 10e-3, 1e-15);
  EXPECT_EQ(tl.PivotBusyUntil(), 150.0);
}

TEST(Actuators, PivotStopsAtItsMechanicalLimit) {
  Scenario s = testing::KoreasatScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  Simulator sim(s);
  // 5° of commanded travel against a 4° stop: the pivot stops at 4°.
  sim.AddPivotPulse({0.0, 50.0, rad(0.1)});
  sim.AdvanceTo(100.0);
  EXPECT_NEAR(sim.state()(kPivot), rad(4.0), 1e-9);
}

TEST(Actuators, WheelTorqueIsLimited) {
  Scenario s = testing::KoreasatScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  s.initial.pitch_rad = rad(20.0);  // Kp·θ = 0.056 N·m... make it large with a big gain
  s.control.pitch.Kp_Nm_rad = 10.0;
  Simulator sim(s);
  EXPECT_NEAR(sim.wheel_torque(), s.spacecraft.wheel_torque_max_Nm, 1e-15);
  sim.AdvanceTo(1.0);
  // ḣ at the limit for a second: h grew by 0.1 N·m·s.
  EXPECT_NEAR(sim.state()(kH) - s.initial.h_Nms, 0.1, 1e-3);
}

TEST(Actuators, WheelStopsAtTheEdgeOfItsMomentumRange) {
  Scenario s = testing::KoreasatScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_max_Nms;
  s.initial.pitch_rad = rad(1.0);  // the loop wants more momentum
  Simulator sim(s);
  EXPECT_EQ(sim.wheel_torque(), 0.0);
}

TEST(Actuators, TorquerPolarityIsValidated) {
  Simulator sim(testing::KoreasatScenario());
  EXPECT_THROW(sim.SetTorquerPolarity(2), std::invalid_argument);
  sim.SetTorquerPolarity(-1);
  EXPECT_EQ(sim.inputs().torquer_polarity, -1);
}

TEST(Telemetry, EarthSensorNoiseHasTheScenarioVarianceAndIsSeeded) {
  const Scenario s = testing::KoreasatScenario();
  Simulator a(s), b(s);
  double sum2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    a.AdvanceTo(2.0 * k);
    b.AdvanceTo(2.0 * k);
    const TelemetryFrame fa = a.SampleTelemetry(), fb = b.SampleTelemetry();
    ASSERT_EQ(fa.roll_meas_rad, fb.roll_meas_rad) << "same seed, same noise";
    const double e = fa.roll_meas_rad - fa.truth(kRoll);
    sum2 += e * e;
  }
  EXPECT_NEAR(sum2 / n, s.sensors.earth_sensor_noise_var_rad2, 0.1 * s.sensors.earth_sensor_noise_var_rad2);
}

}  // namespace
}  // namespace tiltops::sim
