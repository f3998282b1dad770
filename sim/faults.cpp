#include "sim/faults.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include "sim/orbit.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string FormatTime(double t) { return std::isfinite(t) ? util::FormatClock(t) : "end of run"; }

}  // namespace

bool ActsOnDynamics(FaultKind kind) {
  switch (kind) {
    case FaultKind::kWheelTorqueDegradation:
    case FaultKind::kPivotStuck:
    case FaultKind::kPivotDrift:
    case FaultKind::kTorquerStuckOn:
    case FaultKind::kTorquerFailedOff:
    case FaultKind::kTorquerReversed:
    case FaultKind::kGeomagneticDisturbance:
      return true;
    default:
      return false;
  }
}

FaultModel::FaultModel(const Scenario& s) : elements_(s.orbit.elements), epoch_unix_s_(s.orbit.epoch_unix_s) {
  for (const FaultSpec& f : s.faults) Add(f, "scenario", 0.0);
  Update(0.0);
}

int FaultModel::Add(const FaultSpec& spec, const std::string& origin, double now) {
  if (std::string why = ValidateFault(spec); !why.empty()) throw std::invalid_argument(why);
  Entry e;
  e.spec = spec;
  e.start = std::max(spec.at_s, now);
  e.end = spec.open_ended() ? kInf : e.start + spec.duration_s;
  specs_.push_back(e);
  const int id = static_cast<int>(specs_.size());
  FaultStatus st;
  st.id = id;
  st.kind = spec.kind;
  st.text = DescribeFault(spec);
  st.origin = origin;
  st.start = e.start;
  st.end = e.end;
  statuses_.push_back(st);
  events_.push_back({now, id,
                     fmt::format("fault #{} {} scheduled by {}: {} to {}", id, st.text, origin, FormatTime(e.start),
                                 FormatTime(e.end))});
  Update(std::max(now, t_));
  return id;
}

bool FaultModel::Clear(int id, double now) {
  if (id < 1 || id > static_cast<int>(specs_.size())) return false;
  Entry& e = specs_[static_cast<size_t>(id - 1)];
  if (e.cleared || e.end <= now) return false;
  e.end = std::max(now, e.start);
  if (e.start > now) e.start = e.end;  // never begins
  e.cleared = true;
  FaultStatus& st = statuses_[static_cast<size_t>(id - 1)];
  st.start = e.start;
  st.end = e.end;
  st.cleared = true;
  events_.push_back({now, id, fmt::format("fault #{} {} cleared", id, st.text)});
  Update(std::max(now, t_));
  return true;
}

void FaultModel::Update(double t) {
  t_ = std::max(t_, t);
  for (size_t i = 0; i < specs_.size(); ++i) {
    Entry& e = specs_[i];
    FaultStatus& st = statuses_[i];
    if (!e.begun && e.start <= t_ && e.start < e.end) {
      e.begun = true;
      events_.push_back({e.start, st.id, fmt::format("fault #{} {} begins", st.id, st.text)});
    }
    if (e.begun && !e.ended && e.end <= t_) {
      e.ended = true;
      if (!e.cleared) events_.push_back({e.end, st.id, fmt::format("fault #{} {} ends", st.id, st.text)});
    }
    st.active = Live(e, t_);
  }
}

const FaultSpec* FaultModel::spec(int id) const {
  if (id < 1 || id > static_cast<int>(specs_.size())) return nullptr;
  return &specs_[static_cast<size_t>(id - 1)].spec;
}

bool FaultModel::Active(FaultKind kind, double t) const {
  return std::any_of(specs_.begin(), specs_.end(), [&](const Entry& e) { return e.spec.kind == kind && Live(e, t); });
}

double FaultModel::NextDynamicsEdgeAfter(double t) const {
  double next = kInf;
  for (const Entry& e : specs_) {
    if (!ActsOnDynamics(e.spec.kind) || !(e.start < e.end)) continue;
    if (e.start > t) next = std::min(next, e.start);
    if (e.end > t) next = std::min(next, e.end);
  }
  return next;
}

PiecewiseInputs FaultModel::ApplyToInputs(const PiecewiseInputs& onboard, double t) const {
  PiecewiseInputs u = onboard;
  bool stuck = false, failed_off = false, reversed = false;
  int stuck_polarity = 0;
  double drift = 0.0;
  for (const Entry& e : specs_) {
    if (!Live(e, t)) continue;
    switch (e.spec.kind) {
      case FaultKind::kPivotStuck: stuck = true; break;
      case FaultKind::kPivotDrift: drift += e.spec.value; break;
      case FaultKind::kWheelTorqueDegradation: u.wheel_torque_factor *= e.spec.value; break;
      case FaultKind::kGeomagneticDisturbance: u.field_factor *= e.spec.value; break;
      case FaultKind::kTorquerFailedOff: failed_off = true; break;
      case FaultKind::kTorquerReversed: reversed = true; break;
      case FaultKind::kTorquerStuckOn:
        if (e.latched_polarity == 0) e.latched_polarity = onboard.torquer_polarity != 0 ? onboard.torquer_polarity : 1;
        stuck_polarity = e.latched_polarity;
        break;
      default: break;
    }
  }
  u.pivot_rate = stuck ? 0.0 : u.pivot_rate + drift;
  // A failed coil gives nothing; a stuck driver holds its polarity; a reversed harness
  // inverts what the driver puts out.
  int p = stuck_polarity != 0 ? stuck_polarity : u.torquer_polarity;
  if (reversed) p = -p;
  if (failed_off) p = 0;
  u.torquer_polarity = p;
  return u;
}

double FaultModel::EarthSensorNoiseFactor(double t) const {
  double f = 1.0;
  for (const Entry& e : specs_) {
    if (e.spec.kind == FaultKind::kEarthSensorNoise && Live(e, t)) f *= e.spec.value;
  }
  return f;
}

bool FaultModel::EarthSensorDropped(double t) const { return Active(FaultKind::kEarthSensorDropout, t); }

Eigen::Vector2d FaultModel::EarthSensorOffset(double t) const {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  for (const Entry& e : specs_) {
    if (!Live(e, t)) continue;
    if (e.spec.kind == FaultKind::kEarthSensorBias) {
      offset(e.spec.axis == FaultAxis::kRoll ? 0 : 1) += e.spec.value;
    } else if (e.spec.kind == FaultKind::kSensorIntrusion) {
      const IntrusionGeometry g = Intrusion(e.spec.body, t);
      offset += e.spec.value * g.weight * Eigen::Vector2d(g.roll_dir, g.pitch_dir);
    }
  }
  return offset;
}

IntrusionGeometry FaultModel::Intrusion(FaultBody body, double t) const {
  const CartesianState sc = ElementsToState(PropagateElements(elements_, t));
  const double t_tt = TtSecondsSinceJ2000(epoch_unix_s_ + t);
  // The Sun and Moon series are EME2000; the orbit is in the mean equator of its epoch.
  const Eigen::Vector3d body_pos = MeanOfDateFromEme2000(TtSecondsSinceJ2000(epoch_unix_s_)) *
                                   (body == FaultBody::kSun ? SunPositionEme2000(t_tt) : MoonPositionEme2000(t_tt));
  const Eigen::Matrix3d o = OrbitFrame(sc);  // columns o1 (zenith), o2, o3
  const Eigen::Vector3d d = (body_pos - sc.r_m).normalized();
  const Eigen::Vector3d nadir = -o.col(0);
  IntrusionGeometry g;
  g.nadir_angle_rad = std::acos(std::clamp(d.dot(nadir), -1.0, 1.0));
  g.limb_rad = std::asin(kEarthRadius_m / sc.r_m.norm());
  g.weight = std::max(0.0, 1.0 - std::abs(g.nadir_angle_rad - g.limb_rad) / kIntrusionHalfWidth_rad);
  const double along = d.dot(o.col(1)), normal = d.dot(o.col(2));
  const double across = std::hypot(along, normal);
  if (across > 0.0) {
    g.roll_dir = -normal / across;
    g.pitch_dir = along / across;
  }
  return g;
}

double FaultModel::ExtraUplinkDelay(double t) const {
  double delay = 0.0;
  for (const Entry& e : specs_) {
    if (e.spec.kind == FaultKind::kUplinkDelay && Live(e, t)) delay += e.spec.value;
  }
  return delay;
}

}  // namespace tiltops::sim
