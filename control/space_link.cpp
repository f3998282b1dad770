#include "control/space_link.hpp"

#include <algorithm>

namespace tiltops::control {
namespace {
// As the simulator keeps its own timeline: what ended an hour ago is no longer asked for.
constexpr double kPruneAge_s = 3600.0;
}  // namespace

void SpaceLink::SetTorquerPolarity(int polarity) {
  const double t = sim_->time();
  commanded_.SetTorquer(t, polarity);
  commanded_.Prune(t - kPruneAge_s);
  Pending p;
  p.what = What::kTorquer;
  p.polarity = polarity;
  Route(p);
}

void SpaceLink::SetPitchReference(double ref_rad, double rate_rad_s) {
  const double t = sim_->time();
  commanded_.SetPitchReference(t, ref_rad, rate_rad_s);
  commanded_.Prune(t - kPruneAge_s);
  Pending p;
  p.what = What::kPitch;
  p.ref = ref_rad;
  p.rate = rate_rad_s;
  Route(p);
}

void SpaceLink::AddPivotPulse(const sim::PivotPulse& pulse) {
  commanded_.AddPivotPulse(pulse);
  Pending p;
  p.what = What::kPivot;
  p.pulse = pulse;
  Route(p);
}

void SpaceLink::Route(Pending p) {
  const double t = sim_->time();
  const sim::FaultModel& faults = sim_->faults();
  if (faults.UplinkBlocked(t)) {
    ++lost_;
    return;
  }
  const double delay = faults.ExtraUplinkDelay(t);
  if (delay <= 0.0) {
    Deliver(p);
    return;
  }
  ++delayed_;
  p.t_arrive = t + delay;
  if (p.what == What::kPivot) {  // the onboard timer starts the pulse when it arrives
    p.pulse.t_start += delay;
    p.pulse.t_end += delay;
  }
  const auto it = std::upper_bound(pending_.begin(), pending_.end(), p.t_arrive,
                                   [](double ta, const Pending& q) { return ta < q.t_arrive; });
  pending_.insert(it, p);
}

void SpaceLink::DeliverDue() {
  const double t = sim_->time();
  while (!pending_.empty() && pending_.front().t_arrive <= t) {
    const Pending p = pending_.front();
    pending_.erase(pending_.begin());
    Deliver(p);
  }
}

void SpaceLink::Deliver(const Pending& p) {
  switch (p.what) {
    case What::kTorquer: sim_->SetTorquerPolarity(p.polarity); break;
    case What::kPitch: sim_->SetPitchReference(p.ref, p.rate); break;
    case What::kPivot: {
      // A pulse whose start has passed while it was on its way runs for what is left.
      sim::PivotPulse pulse = p.pulse;
      pulse.t_start = std::max(pulse.t_start, sim_->time());
      if (pulse.t_end > pulse.t_start) sim_->AddPivotPulse(pulse);
      break;
    }
  }
}

}  // namespace tiltops::control
