// The space link between the ground and the spacecraft (issue 11): what the ground believes
// it commanded, and what actually reaches the spacecraft and comes back.
//
// The ground keeps its own record of every command it executed (`commanded()`, the timeline
// the EKF replays: the ground knows what it sent, never what was received). The same
// command is delivered to the truth simulator unless an uplink fault intervenes: during an
// uplink_loss it never arrives; during an uplink_delay it arrives delay_s later (a pivot
// pulse starts late, a torquer switch or pitch reference takes effect late). During a
// telemetry_gap no frame reaches the ground. The faults themselves live in the truth
// (sim/faults.hpp); the ground sees them only as telemetry that disagrees with its record.
#pragma once

#include <vector>

#include "sim/actuators.hpp"
#include "sim/simulator.hpp"

namespace tiltops::control {

class SpaceLink {
 public:
  explicit SpaceLink(sim::Simulator& spacecraft) : sim_(&spacecraft) {}

  // What the ground commanded and believes executed.
  const sim::ActuatorTimeline& commanded() const { return commanded_; }

  // A command the ground executes now (the simulator's time): recorded, and uplinked.
  void SetTorquerPolarity(int polarity);
  void SetPitchReference(double ref_rad, double rate_rad_s);
  void AddPivotPulse(const sim::PivotPulse& pulse);

  // The next time a delayed command reaches the spacecraft (sim::kNever: none on its way).
  double NextDelivery() const { return pending_.empty() ? sim::kNever : pending_.front().t_arrive; }
  // Hands the spacecraft every delayed command due by now.
  void DeliverDue();
  // Whether the frame sampled now reaches the ground.
  bool Downlinks() const { return !sim_->faults().TelemetryBlocked(sim_->time()); }

  int lost() const { return lost_; }        // commands that never reached the spacecraft
  int delayed() const { return delayed_; }  // commands that reached it late
  long frames_lost() const { return frames_lost_; }
  void CountLostFrame() { ++frames_lost_; }

 private:
  enum class What { kTorquer, kPitch, kPivot };
  struct Pending {
    double t_arrive = 0.0;
    What what = What::kTorquer;
    int polarity = 0;
    double ref = 0.0, rate = 0.0;
    sim::PivotPulse pulse;
  };
  // Lost, delivered now or queued for later, as the uplink faults say.
  void Route(Pending p);
  void Deliver(const Pending& p);

  sim::Simulator* sim_;
  sim::ActuatorTimeline commanded_;
  std::vector<Pending> pending_;  // by arrival time, first in first out at equal times
  int lost_ = 0, delayed_ = 0;
  long frames_lost_ = 0;
};

}  // namespace tiltops::control
