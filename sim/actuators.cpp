#include "sim/actuators.hpp"

#include <algorithm>

namespace tiltops::sim {
namespace {

// Index of the last entry with entry.t <= t, or -1.
template <typename V>
long LastAtOrBefore(const V& v, double t) {
  long k = static_cast<long>(v.size()) - 1;
  while (k >= 0 && v[static_cast<size_t>(k)].t > t) --k;
  return k;
}

template <typename V>
void InsertSorted(V& v, typename V::value_type e) {
  auto it = std::upper_bound(v.begin(), v.end(), e.t,
                             [](double t, const auto& x) { return t < x.t; });
  v.insert(it, e);
}

}  // namespace

void ActuatorTimeline::SetTorquer(double t, int polarity) {
  InsertSorted(torquer_, TorquerChange{t, polarity});
}

void ActuatorTimeline::SetPitchReference(double t, double ref_rad, double rate_rad_s) {
  InsertSorted(pitch_, PitchChange{t, ref_rad, rate_rad_s});
}

void ActuatorTimeline::AddPivotPulse(const PivotPulse& pulse) {
  auto it = std::upper_bound(pulses_.begin(), pulses_.end(), pulse.t_start,
                             [](double t, const PivotPulse& p) { return t < p.t_start; });
  pulses_.insert(it, pulse);
}

PiecewiseInputs ActuatorTimeline::At(double t) const {
  PiecewiseInputs u;
  if (long k = LastAtOrBefore(torquer_, t); k >= 0) u.torquer_polarity = torquer_[k].polarity;
  if (long k = LastAtOrBefore(pitch_, t); k >= 0) {
    u.pitch_ref = pitch_[k].ref;
    u.pitch_ref_rate = pitch_[k].rate;
    u.pitch_ref_t_s = pitch_[k].t;
  }
  for (const PivotPulse& p : pulses_) {
    if (p.t_start > t) break;
    if (t < p.t_end) u.pivot_rate += p.rate_rad_s;
  }
  return u;
}

double ActuatorTimeline::NextEdgeAfter(double t) const {
  double next = kNever;
  // The first change after t (both lists are sorted by time; an hour of 20-s pitch updates
  // is 180 entries, asked for at every frame and every solver segment).
  const auto after = [t](const auto& v) {
    const auto it = std::upper_bound(v.begin(), v.end(), t, [](double tt, const auto& x) { return tt < x.t; });
    return it == v.end() ? kNever : it->t;
  };
  next = std::min(next, after(torquer_));
  next = std::min(next, after(pitch_));
  for (const PivotPulse& p : pulses_) {
    if (p.t_start > t) { next = std::min(next, p.t_start); break; }
    if (p.t_end > t) next = std::min(next, p.t_end);
  }
  return next;
}

double ActuatorTimeline::PivotBusyUntil() const {
  double busy = -kNever;
  for (const PivotPulse& p : pulses_) busy = std::max(busy, p.t_end);
  return busy;
}

double ActuatorTimeline::RemainingPivotChange(double t) const {
  double change = 0.0;
  for (const PivotPulse& p : pulses_) {
    if (p.t_end > t) change += p.rate_rad_s * (p.t_end - std::max(t, p.t_start));
  }
  return change;
}

void ActuatorTimeline::Prune(double t) {
  // What comes before the last change at or before t is never read again (every lookup
  // finds the last change at or before its time, and asks for times after t). It leaves
  // in batches: erasing one change at every 20-s pitch update moved the hour behind it
  // each time (1,600 instructions a call, twice an update).
  constexpr long kBatch = 64;
  auto prune = [t](auto& v) {
    const auto after = std::upper_bound(v.begin(), v.end(), t, [](double tt, const auto& x) { return tt < x.t; });
    const long k = static_cast<long>(after - v.begin()) - 1;  // the last change at or before t
    if (k >= kBatch) v.erase(v.begin(), v.begin() + k);
  };
  prune(torquer_);
  prune(pitch_);
  std::erase_if(pulses_, [t](const PivotPulse& p) { return p.t_end < t; });
}

}  // namespace tiltops::sim
