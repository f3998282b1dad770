// The spacecraft's commanded inputs as a timeline of piecewise-constant values: torquer
// polarity, uplinked pitch reference, and pivot-rate pulses executed by the onboard
// timer. The truth simulator integrates across it (every change is an integration
// boundary); the ground EKF replays the same timeline, because the ground knows what it
// commanded and when it was executed.
#pragma once

#include <limits>
#include <vector>

#include "sim/dynamics.hpp"

namespace tiltops::sim {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

struct PivotPulse {
  double t_start = 0.0, t_end = 0.0;
  double rate_rad_s = 0.0;
};

class ActuatorTimeline {
 public:
  void SetTorquer(double t, int polarity);
  void SetPitchReference(double t, double ref_rad, double rate_rad_s);
  void AddPivotPulse(const PivotPulse& pulse);

  // Inputs in force on [t, NextEdgeAfter(t)).
  PiecewiseInputs At(double t) const;
  // The first time > t at which any input changes (kNever if none is scheduled).
  double NextEdgeAfter(double t) const;
  // The last time a pulse is scheduled to end (the pivot is busy until then).
  double PivotBusyUntil() const;
  // The pivot change still to come from pulses running or scheduled after t.
  double RemainingPivotChange(double t) const;
  // Forget what ended before t, the torquer and pitch changes in batches of 64 (keeps what
  // is needed to answer At(t') for t' >= t; older changes may stay until the next batch).
  void Prune(double t);

 private:
  struct TorquerChange { double t; int polarity; };
  struct PitchChange { double t; double ref, rate; };
  std::vector<TorquerChange> torquer_;
  std::vector<PitchChange> pitch_;
  std::vector<PivotPulse> pulses_;
};

}  // namespace tiltops::sim
