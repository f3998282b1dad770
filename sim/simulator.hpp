// The truth simulator: exact nonlinear attitude dynamics (sim/dynamics.hpp) integrated by
// CVODE across the actuator timeline, the onboard pitch loop, actuator limits, and the
// telemetry the spacecraft downlinks (Earth sensor with seeded Gaussian noise), and the
// faults an instructor injects (sim/faults.hpp): the timeline holds what the spacecraft
// received; the fault model turns it into what the spacecraft does.
#pragma once

#include <memory>
#include <random>

#include "sim/actuators.hpp"
#include "sim/dynamics.hpp"
#include "sim/environment.hpp"
#include "sim/faults.hpp"
#include "sim/integrator.hpp"
#include "sim/scenario.hpp"
#include "sim/telemetry.hpp"

namespace tiltops::sim {

RigidBodyModel MakeRigidBodyModel(const Scenario& scenario);
// Truth initial state of a scenario: its Euler angles, the orbit frame's rate plus the
// given deviation, the wheel momentum and pivot angle.
Vector8<double> MakeInitialState(const Scenario& scenario, const RigidBodyModel& model);

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, reinits = 0, error_test_failures = 0, nonlinear_failures = 0;
};

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario);

  const RigidBodyModel& model() const { return model_; }
  const Environment& environment() const { return environment_; }
  double time() const { return t_; }
  const Vector8<double>& state() const { return x_; }
  const ActuatorTimeline& timeline() const { return timeline_; }
  PiecewiseInputs inputs() const { return timeline_.At(t_); }  // as received on board
  // The inputs the spacecraft really applies now (after the faults).
  PiecewiseInputs applied_inputs() const { return faults_.ApplyToInputs(timeline_.At(t_), t_); }
  // The geomagnetic field at the spacecraft now, body axes (after the faults), T.
  Eigen::Vector3d field_body() const { return applied_inputs().field_factor * environment_.FieldBody(t_, x_); }
  double wheel_torque() const;

  // Integrates to t (>= time()), stopping exactly at every input edge on the way. The
  // solver never steps past t_hold either: a caller that may change an input at t_hold
  // (a pitch-reference update) finds the solver standing exactly there and the
  // integration continues without a restart. Throws std::runtime_error when CVODE fails.
  void AdvanceTo(double t, double t_hold = kNever);

  // Input changes take effect at the current time.
  void SetTorquerPolarity(int polarity);
  void SetPitchReference(double ref_rad, double rate_rad_s);
  // A pivot pulse executed by the onboard timer, starting at or after now.
  void AddPivotPulse(const PivotPulse& pulse);

  // The frame downlinked at the current time (draws the sensor noise). Earth-sensor faults
  // act here; a dropout gives NaN roll and pitch.
  TelemetryFrame SampleTelemetry();

  // --- faults (instructor only) ---
  const FaultModel& faults() const { return faults_; }
  // Schedules a fault (at or after now); throws std::invalid_argument for a bad spec.
  int InjectFault(const FaultSpec& spec, const std::string& origin);
  bool ClearFault(int id);

  IntegratorStats stats() const;

 private:
  static void Rhs(double t, const double* y, double* ydot, void* self);

  Scenario scenario_;
  RigidBodyModel model_;
  Environment environment_;
  ActuatorTimeline timeline_;
  FaultModel faults_;
  std::unique_ptr<CvodeIntegrator> integrator_;
  PiecewiseInputs segment_inputs_;  // inputs of the segment being integrated
  mutable PivotSinCos pivot_trig_;   // Rhs's γ (it is const: the solver's callback)
  double t_ = 0.0;
  Vector8<double> x_;
  bool needs_reinit_ = true;
  bool landed_exactly_ = false;  // the solver's internal time is time() (not past it)
  long seq_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double sigma_es_ = 0.0, sigma_h_ = 0.0;
};

}  // namespace tiltops::sim
