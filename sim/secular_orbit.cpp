// The secular-perturbed orbit of a long run; see sim/secular_orbit.hpp.
#include "sim/secular_orbit.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "sim/ephemeris.hpp"
#include "sim/orbit.hpp"
#include "sim/earth_orientation.hpp"

namespace tiltops::sim {
namespace {

double WrapTwoPi(double x) {
  double y = std::fmod(x, 2.0 * kPi);
  if (y < 0.0) y += 2.0 * kPi;
  return y;
}

}  // namespace

double EastWestCycleOffset(double t_s, double accel, double b) {
  if (accel == 0.0 || !(b > 0.0)) return 0.0;
  const double abs_a = std::abs(accel);
  const double c = std::sqrt(b / abs_a);
  const double period = 4.0 * c;
  const double rate0 = 2.0 * std::sqrt(b * abs_a);  // drift rate just after a manoeuvre
  // On the slot, moving upstream, at τ0 = c (2 − √2) into the cycle.
  double tau = std::fmod(t_s + c * (2.0 - std::sqrt(2.0)), period);
  if (tau < 0.0) tau += period;
  return std::copysign(1.0, accel) * (b - rate0 * tau + 0.5 * abs_a * tau * tau);
}

SecularOrbit::SecularOrbit(const OrbitParams& orbit, double cycle_origin_unix_s, SecularTerms terms)
    : a_m_(orbit.elements.a_m),
      t0_(orbit.epoch_unix_s),
      cycle_origin_(cycle_origin_unix_s),
      terms_(terms) {
  const OrbitElements& el = orbit.elements;
  if (!(el.a_m > kEarthRadius_m) || !(el.e >= 0.0 && el.e < 1.0) || !std::isfinite(t0_)) {
    throw std::invalid_argument(fmt::format(
        "secular orbit: needs a closed orbit (a > the Earth's radius, 0 <= e < 1) at a finite "
        "epoch, got a = {} m, e = {}", el.a_m, el.e));
  }
  // The epoch elements are of date (the mean equator and equinox of the epoch, OrbitParams).
  epoch_of_date_ = el;
  // The east–west station keeping holds the mean longitude on the slot: l advances at the
  // Earth's rate of date, whatever the given a says (KOREASAT's a = 42166.9 km is 2.7 km
  // above synchronous: left to itself it drifts 0.035 deg/day west, 12.8 deg in a year).
  n_ = kEarthRate_rad_s;
  varpi_ = epoch_of_date_.raan_rad + epoch_of_date_.argp_rad;
  l0_ = varpi_ + TrueToMeanAnomaly(epoch_of_date_.nu_rad, epoch_of_date_.e);
  slot_lon_ = std::isfinite(orbit.slot_lon_rad) ? orbit.slot_lon_rad
                                                : Ephemeris(orbit).MeanLongitudeRad(0.0);
  lon_accel_ = CalcTriaxialityLongitudeAccel(slot_lon_, a_m_);
  dl0_ = EastWestCycleOffset(t0_ - cycle_origin_, lon_accel_);
  // The normal in EME2000, where the Sun and Moon torques are integrated.
  const Eigen::Vector3d w0 = MeanOfDateFromEme2000(TtSecondsSinceJ2000(t0_)).transpose() * OrbitNormal(el.i_rad, el.raan_rad);
  forward_.push_back({w0, CalcOrbitNormalRate(w0, t0_, a_m_, terms_)});
}

const SecularOrbit::Node& SecularOrbit::NodeAt(long k) const {
  if (k >= 0) {
    const auto want = static_cast<std::size_t>(k);
    while (forward_.size() <= want) {
      const double t = t0_ + static_cast<double>(forward_.size() - 1) * kSecularNodeStep_s;
      const Eigen::Vector3d w = StepOrbitNormal(forward_.back().w, t, kSecularNodeStep_s, a_m_, terms_);
      forward_.push_back({w, CalcOrbitNormalRate(w, t + kSecularNodeStep_s, a_m_, terms_)});
    }
    return forward_[want];
  }
  const auto want = static_cast<std::size_t>(-k - 1);
  while (backward_.size() <= want) {
    const Eigen::Vector3d& from = backward_.empty() ? forward_.front().w : backward_.back().w;
    const double t = t0_ - static_cast<double>(backward_.size()) * kSecularNodeStep_s;
    const Eigen::Vector3d w = StepOrbitNormal(from, t, -kSecularNodeStep_s, a_m_, terms_);
    backward_.push_back({w, CalcOrbitNormalRate(w, t - kSecularNodeStep_s, a_m_, terms_)});
  }
  return backward_[want];
}

Eigen::Vector3d SecularOrbit::NormalEme2000At(double t) const {
  const double x = (t - t0_) / kSecularNodeStep_s;
  if (!std::isfinite(x) || std::abs(x) > 1e6) {  // 1e6 nodes: 1,370 years
    throw std::invalid_argument(fmt::format("secular orbit: time {} s is not within 1,000 years of the epoch", t));
  }
  const long k = static_cast<long>(std::floor(x));
  const double s = x - static_cast<double>(k);
  const Node b = NodeAt(k + 1);  // copies: computing a node may grow the table
  const Node a = NodeAt(k);
  // Cubic Hermite on the node values and rates.
  const double s2 = s * s, s3 = s2 * s, h = kSecularNodeStep_s;
  const Eigen::Vector3d w = (2.0 * s3 - 3.0 * s2 + 1.0) * a.w + (s3 - 2.0 * s2 + s) * h * a.w_dot +
                            (-2.0 * s3 + 3.0 * s2) * b.w + (s3 - s2) * h * b.w_dot;
  return w.normalized();
}

OrbitElements SecularOrbit::ElementsAt(double t) const {
  OrbitElements el = epoch_of_date_;
  InclinationAndNode(MeanOfDateFromEme2000(TtSecondsSinceJ2000(t)) * NormalEme2000At(t), el.i_rad,
                     el.raan_rad);
  const double l = l0_ + n_ * (t - t0_) + EastWestCycleOffset(t - cycle_origin_, lon_accel_) - dl0_;
  el.argp_rad = WrapTwoPi(varpi_ - el.raan_rad);
  el.nu_rad = MeanToTrueAnomaly(WrapTwoPi(l - varpi_), el.e);
  return el;
}

}  // namespace tiltops::sim
