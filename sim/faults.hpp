// The fault model (issue 11): which faults exist, when each is active, and what each does
// to the truth. The simulator (sim/simulator.cpp) asks it for the inputs the spacecraft
// really applies and for the Earth sensor's errors; the space link (control/space_link.hpp)
// asks it whether frames and commands get through. Nothing here is visible to the ground.
//
//   Actuators, on the inputs in force (sim/dynamics.hpp PiecewiseInputs):
//     pivot_stuck              γ̇ = 0                         pivot_drift  γ̇ += rate
//     torquer_failed_off       p = 0                          torquer_stuck_on  p = p(onset) or +1
//     torquer_reversed         p = −p                         wheel_torque_degradation  ḣ ×= factor
//     geomagnetic_disturbance  B ×= factor (the torquer torque M × B scales with it)
//   Earth sensor, on the frame: φ_m = φ + f σ n + b + s(t) (and θ_m likewise), where f is the
//   noise factor, b the bias and s the intrusion spike; dropout: no φ_m, θ_m (NaN).
//   Intrusion of a bright body (Sun or Moon, sim/sun_moon.hpp) into the Earth sensor: with
//   n̂ the nadir, d̂ the body's direction from the spacecraft, α = ∠(d̂, n̂) and the Earth's
//   angular radius ρ = asin(R⊕/r), the sensor sees the body while |α − ρ| < w
//   (w = kIntrusionHalfWidth_rad, the detector's field at the horizon). The body makes the
//   horizon look displaced toward it, so the Earth's centre appears shifted toward the body:
//   s = A (1 − |α − ρ|/w) (−d̂·o3, +d̂·o2)/|d̂⊥| in (roll, pitch), A the peak. For the Sun at
//   declination δ this happens where cos δ cos H = cos ρ, H the hour angle from local
//   midnight: ±35 min around midnight at the equinoxes and never once |δ| > ρ + w (the
//   season's pattern); the Moon's times follow its phase and declination.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sim/dynamics.hpp"
#include "sim/fault_spec.hpp"
#include "sim/scenario.hpp"

namespace tiltops::sim {

inline constexpr double kIntrusionHalfWidth_rad = 1.5 * 3.14159265358979323846 / 180.0;

// One fault as the instructor sees it.
struct FaultStatus {
  int id = 0;
  FaultKind kind = FaultKind::kPivotStuck;
  std::string text;    // DescribeFault
  std::string origin;  // "scenario", "instructor", ...
  double start = 0.0;  // s from the run start
  double end = 0.0;    // scheduled end or the time it was cleared; +inf: open-ended
  bool active = false; // at the model's time (Update)
  bool cleared = false;
};

// The instructor's record: a fault injected, begun, ended or cleared.
struct FaultEvent {
  double t_s = 0.0;
  int id = 0;
  std::string text;
};

// Where a bright body stands relative to the Earth sensor's view at one instant.
struct IntrusionGeometry {
  double nadir_angle_rad = 0.0;  // α
  double limb_rad = 0.0;         // ρ
  double weight = 0.0;           // 1 − |α − ρ|/w, clipped at 0
  double roll_dir = 0.0, pitch_dir = 0.0;  // unit direction of the apparent shift
};

class FaultModel {
 public:
  // From the truth scenario (its orbit places the spacecraft for the intrusion geometry);
  // the scenario's own `faults` are scheduled with origin "scenario".
  explicit FaultModel(const Scenario& truth_scenario);

  // Schedules a fault (spec.at_s < now starts it now). Throws std::invalid_argument with
  // ValidateFault's message. Returns its id (1, 2, ...).
  int Add(const FaultSpec& spec, const std::string& origin, double now);
  // Ends a fault now (a scheduled one never starts). False: no such fault, or it is over.
  bool Clear(int id, double now);
  // Brings the active flags and the event record up to t (t never decreases).
  void Update(double t);

  const std::vector<FaultStatus>& statuses() const { return statuses_; }
  const std::vector<FaultEvent>& events() const { return events_; }
  const FaultSpec* spec(int id) const;
  bool Active(FaultKind kind, double t) const;
  bool any() const { return !specs_.empty(); }

  // The first time > t at which a fault acting on the dynamics begins or ends.
  double NextDynamicsEdgeAfter(double t) const;
  // The inputs the spacecraft applies on [t, next edge) when `onboard` is what it received.
  // A stuck torquer's polarity is latched the first time it is asked with the fault active
  // (the simulator asks at the fault's onset, an integration edge).
  PiecewiseInputs ApplyToInputs(const PiecewiseInputs& onboard, double t) const;

  // Earth sensor at t.
  double EarthSensorNoiseFactor(double t) const;
  bool EarthSensorDropped(double t) const;
  Eigen::Vector2d EarthSensorOffset(double t) const;  // (roll, pitch) rad: bias + intrusion
  IntrusionGeometry Intrusion(FaultBody body, double t) const;

  // Space link at t.
  bool TelemetryBlocked(double t) const { return Active(FaultKind::kTelemetryGap, t); }
  bool UplinkBlocked(double t) const { return Active(FaultKind::kUplinkLoss, t); }
  double ExtraUplinkDelay(double t) const;  // s

 private:
  struct Entry {
    FaultSpec spec;
    double start = 0.0, end = 0.0;  // [start, end)
    mutable int latched_polarity = 0;  // torquer_stuck_on, once active
    bool begun = false, ended = false, cleared = false;
  };
  bool Live(const Entry& e, double t) const { return e.start <= t && t < e.end; }

  OrbitElements elements_;
  double epoch_unix_s_ = 0.0;
  std::vector<Entry> specs_;  // index = id − 1
  std::vector<FaultStatus> statuses_;
  std::vector<FaultEvent> events_;
  double t_ = 0.0;
};

// True for the kinds whose onset or end changes the equations of motion.
bool ActsOnDynamics(FaultKind kind);

}  // namespace tiltops::sim
