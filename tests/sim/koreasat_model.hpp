// The paper's KOREASAT constants as a C++ scenario, for unit tests of sim/ and control/
// that must not depend on the Lua loader. Integration tests load the real scenario file.
#pragma once

#include "sim/scenario.hpp"
#include "sim/units.hpp"

namespace tiltops::testing {

inline sim::Scenario KoreasatScenario() {
  sim::Scenario s;
  s.name = "koreasat_test";
  s.seed = 7;
  auto& sc = s.spacecraft;
  sc.Ix = 16533 * kInLbfToNm;
  sc.Iy = 16374 * kInLbfToNm;
  sc.Iz = 3565 * kInLbfToNm;
  sc.h_nominal_Nms = 475 * kInLbfToNm;
  sc.h_min_Nms = 0.9 * sc.h_nominal_Nms;
  sc.h_max_Nms = 1.1 * sc.h_nominal_Nms;
  sc.wheel_torque_max_Nm = 0.1;
  sc.pivot_max_rad = rad(4.0);
  sc.pivot_rate_max_rad_s = rad(0.1);
  sc.torquer_dipole_Am2 = 300.0;
  sc.torquer_skew_rad = rad(60.0);
  s.orbit.epoch_utc = "2026-03-20T00:00:00Z";
  s.orbit.epoch_unix_s = 1773964800.0;
  s.orbit.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  s.environment.field_Bz_T = 104.52e-9;
  s.sensors.earth_sensor_noise_var_rad2 = 7.925e-8;
  s.sensors.wheel_noise_var_Nms2 = 0.1 * kInLbfToNm * kInLbfToNm;
  s.sensors.telemetry_period_s = 2.0;
  s.initial.roll_rad = rad(0.5);
  s.initial.pitch_rad = rad(0.05);
  s.initial.yaw_rad = rad(-0.3);
  s.initial.h_Nms = sc.h_nominal_Nms;
  auto& e = s.estimator;
  e.P0_diag = {std::pow(rad(1.0), 2), std::pow(rad(1.0), 2), std::pow(rad(0.2), 2), 1e-10, 1e-10, 1e-10, 0.25};
  e.Q_diag = {1e-16, 1e-16, 1e-16, 1e-18, 1e-18, 1e-18, 1e-3 * kInLbfToNm * kInLbfToNm};
  e.R_diag = {7.925e-8, 7.925e-8, 0.1 * kInLbfToNm * kInLbfToNm};
  e.x0 = {0, 0, 0, 0, 0, kEarthRate_rad_s, sc.h_nominal_Nms};
  auto& c = s.control;
  c.pitch.Kp_Nm_rad = 0.02 * 0.02 * sc.Iz;
  c.pitch.Kd_s = 2 * 0.7 / 0.02;
  c.pivot.first_s = 60.0;
  c.pivot.lead_s = 900.0;
  c.torquer.threshold_rad = rad(0.05);
  s.tolerances = {rad(0.35), rad(0.005), rad(0.4), 2 * 86400.0};
  return s;
}

}  // namespace tiltops::testing
