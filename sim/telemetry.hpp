// One telemetry frame, as the spacecraft downlinks it every telemetry period, plus the
// truth at the same instant (for the recorder and the instructor view; operators and the
// ground loop never read `truth`).
#pragma once

#include "sim/dynamics.hpp"

namespace tiltops::sim {

struct TelemetryFrame {
  double t_s = 0.0;
  long seq = 0;
  // Downlinked: Earth-sensor roll and pitch (noisy), wheel momentum (noisy), pivot
  // potentiometer, torquer polarity.
  double roll_meas_rad = 0.0;
  double pitch_meas_rad = 0.0;
  double h_meas_Nms = 0.0;
  double pivot_rad = 0.0;
  int torquer = 0;
  // Truth, never shown to an operator.
  Vector8<double> truth = Vector8<double>::Zero();
  double wheel_torque_Nm = 0.0;
};

}  // namespace tiltops::sim
