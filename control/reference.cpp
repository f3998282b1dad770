// Reference attitudes of an inclined geostationary orbit (paper Sec. II).
//   Eq. 1  δlat = asin(sin i sin u)                 Eq. 3  δlat ≈ i sin u
//   Eq. 2  tan(u + δlon) = cos i tan u              Eq. 4  δlon ≈ −(i²/4) sin 2u
//   Eq. 5  Δφ = asin[re sin δlat / √(re² + a² − 2 a re cos δlat)]
//   Eq. 6  Δθ = asin[re sin δlon / √(re² + a² − 2 a re cos δlon)]
//   Eq. 7  Δψ = i cos u
//   Eq. 8  t_node = (ω + ν)/ω0,  u = ω0 t_node
//   φ_ref = −Δφ, θ_ref = −Δθ, ψ_ref = −Δψ.
// 3-2-1 Euler angles: C_bo = R1(ψ) R2(φ) R3(θ) (passive), rows = body axes in orbit axes:
//   θ = atan2(C12, C11), φ = −asin(C13), ψ = atan2(C23, C33).
//
// The exact geometric reference: the target is the sub-satellite point of the ideal
// equatorial station, T = re (cos α_s, sin α_s, 0) with α_s = Ω + ω + M(t). The boresight
// −x points from the satellite at T; the pitch axis z is the Earth's pole N projected
// normal to x (the polarization plane keeps N); y = z × x. Expressed in the orbit frame of
// the actual inclined orbit it pins the signs of Eqs. 5–7.
#include "control/reference.hpp"

#include "control/target_reference.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tiltops::control {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kRateHalfStep_s = 5.0;  // central difference over 10 s

double WrapPi(double x) {  // (−π, π]
  double y = std::fmod(x, kTwoPi);
  if (y <= -kPi) y += kTwoPi;
  if (y > kPi) y -= kTwoPi;
  return y;
}

double WrapTwoPi(double x) {  // [0, 2π)
  double y = std::fmod(x, kTwoPi);
  if (y < 0.0) y += kTwoPi;
  if (y >= kTwoPi) y = 0.0;
  return y;
}

// asin of re sin δ / |satellite − target| for a target on the satellite's meridian (Eqs. 5–6).
double OffNadirAngle(double delta_rad, double a_m, double re_m) {
  const double d = std::sqrt(re_m * re_m + a_m * a_m - 2.0 * a_m * re_m * std::cos(delta_rad));
  return std::asin(std::clamp(re_m * std::sin(delta_rad) / d, -1.0, 1.0));
}

}  // namespace

double DeltaLatExact(double i_rad, double u_rad) {
  return std::asin(std::clamp(std::sin(i_rad) * std::sin(u_rad), -1.0, 1.0));
}

double DeltaLonExact(double i_rad, double u_rad) {
  // atan2 keeps u + δlon on the same branch as u (continuous through u = ±π/2).
  return WrapPi(std::atan2(std::cos(i_rad) * std::sin(u_rad), std::cos(u_rad)) - u_rad);
}

double DeltaLatSmall(double i_rad, double u_rad) { return i_rad * std::sin(u_rad); }

double DeltaLonSmall(double i_rad, double u_rad) {
  return -0.25 * i_rad * i_rad * std::sin(2.0 * u_rad);
}

double DeltaRollEq5(double dlat_rad, double a_m, double re_m) {
  return OffNadirAngle(dlat_rad, a_m, re_m);
}

double DeltaPitchEq6(double dlon_rad, double a_m, double re_m) {
  return OffNadirAngle(dlon_rad, a_m, re_m);
}

double DeltaYawEq7(double i_rad, double u_rad) { return i_rad * std::cos(u_rad); }

ReferenceModel::ReferenceModel(const sim::OrbitParams& orbit, double omega0_rad_s)
    : orbit_(orbit), omega0_(omega0_rad_s) {
  const auto& el = orbit_.elements;
  auto fail = [](const std::string& what, double got) {
    std::ostringstream os;
    os.precision(17);
    os << "ReferenceModel: " << what << ", got " << got;
    throw std::invalid_argument(os.str());
  };
  if (!(el.a_m > kEarthRadius_m)) fail("orbit.a must exceed the Earth radius (m)", el.a_m);
  if (!(el.e >= 0.0 && el.e < 1.0)) fail("orbit.e must be in [0, 1)", el.e);
  if (!(omega0_rad_s > 0.0)) fail("omega0 must be > 0 rad/s", omega0_rad_s);
  kepler_.emplace(el);
}

sim::OrbitElements ReferenceModel::ElementsAt(double t_s) const {
  if (secular_) return secular_->ElementsAt(orbit_.epoch_unix_s + t_s);  // issue 13
  return kepler_->ElementsAt(t_s);
}

void ReferenceModel::PropagateSecular(std::shared_ptr<const sim::SecularOrbit> secular) {
  secular_ = std::move(secular);
  cache_ = {};  // what was remembered came from the other model
  cache_next_ = 0;
}

sim::CartesianState ReferenceModel::StateAt(double t_s) const {
  if (secular_) return sim::ElementsToState(ElementsAt(t_s));
  return kepler_->StateAt(t_s);
}

double ReferenceModel::TimeSinceNode(double t_s) const {
  return sim::NodeTimeEq8(ElementsAt(t_s), omega0_);
}

namespace {

// The paper's references −Eqs. 5, 6 (exact Eqs. 1–2) and −Eq. 7 at argument of latitude u.
Attitude321 PaperAttitude(double i_rad, double a_m, double u_rad) {
  Attitude321 p;
  p.roll_rad = -DeltaRollEq5(DeltaLatExact(i_rad, u_rad), a_m);
  p.pitch_rad = -DeltaPitchEq6(DeltaLonExact(i_rad, u_rad), a_m);
  p.yaw_rad = -DeltaYawEq7(i_rad, u_rad);
  return p;
}

// Time of the next crossing after t_s of the argument of latitude u_target (0: ascending
// node, π: descending node), by Newton on u(t) with du/dt = dν/dt.
double NextCrossing(const ReferenceModel& model, double t_s, double u_target) {
  const sim::OrbitElements el0 = model.ElementsAt(t_s);
  const double n = sim::MeanMotion(el0.a_m);
  const double period = kTwoPi / n;
  const double u0 = WrapTwoPi(el0.argp_rad + el0.nu_rad);
  double gap = WrapTwoPi(u_target - u0);
  if (gap == 0.0) gap = kTwoPi;  // already on it: the next one is an orbit later
  double t = t_s + gap / n;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < 20; ++k) {
      const sim::OrbitElements el = model.ElementsAt(t);
      const double residual = WrapPi(el.argp_rad + el.nu_rad - u_target);
      const double q = 1.0 + el.e * std::cos(el.nu_rad);
      const double u_dot = n * q * q / std::pow(1.0 - el.e * el.e, 1.5);
      const double dt = residual / u_dot;
      t -= dt;
      if (std::abs(dt) < 1e-6) break;
    }
    // A crossing within 1 µs of t_s counts as the present one, not the next.
    if (t > t_s + 1e-6) break;
    t += period;  // converged onto the crossing at or before t_s: take the next one
  }
  return t;
}

}  // namespace

double ReferenceModel::NextAscendingNode(double t_s) const { return NextCrossing(*this, t_s, 0.0); }

double ReferenceModel::NextDescendingNode(double t_s) const {
  return NextCrossing(*this, t_s, kPi);
}

Attitude321 ReferenceModel::PaperAt(double t_s, double* t_node_s) const {
  // The frame, the torquer cycle and the pitch cycles ask for the same few instants (now,
  // now ± 5 s, the middle of the next hold): each is solved once and remembered.
  for (const CacheEntry& e : cache_) {
    if (e.t_s == t_s) {
      if (t_node_s != nullptr) *t_node_s = e.t_node_s;
      return e.paper;
    }
  }
  const sim::OrbitElements el = ElementsAt(t_s);
  const double t_node = sim::NodeTimeEq8(el, omega0_);
  if (t_node_s != nullptr) *t_node_s = t_node;
  if (target_) return target_->At(t_s, StateAt(t_s));  // issue 14: a target elsewhere (not cached: it has its own)
  const Attitude321 paper = PaperAttitude(el.i_rad, el.a_m, omega0_ * t_node);
  cache_[cache_next_] = {t_s, t_node, paper};
  cache_next_ = (cache_next_ + 1) % cache_.size();
  ++solves_;
  return paper;
}

void ReferenceModel::Remember(double t_s, double t_node_s, const Attitude321& paper) const {
  if (target_) return;  // PaperAt does not cache a target's reference either
  cache_[cache_next_] = {t_s, t_node_s, paper};
  cache_next_ = (cache_next_ + 1) % cache_.size();
}

std::array<double, 3> ReferenceModel::RateInstants(double t_s) {
  return {t_s, t_s + kRateHalfStep_s, t_s - kRateHalfStep_s};
}

std::pair<Attitude321, Attitude321> ReferenceModel::PaperAndRateAt(double t_s) const {
  const std::array<double, 3> at = RateInstants(t_s);
  const Attitude321 now = PaperAt(at[0]);
  const Attitude321 plus = PaperAt(at[1]);
  const Attitude321 minus = PaperAt(at[2]);
  const double inv = 1.0 / (2.0 * kRateHalfStep_s);
  Attitude321 rate;
  rate.roll_rad = (plus.roll_rad - minus.roll_rad) * inv;
  rate.pitch_rad = (plus.pitch_rad - minus.pitch_rad) * inv;
  rate.yaw_rad = (plus.yaw_rad - minus.yaw_rad) * inv;
  return {now, rate};
}

ReferenceSample ReferenceModel::At(double t_s) const {
  const sim::OrbitElements el = ElementsAt(t_s);
  const sim::CartesianState s = sim::ElementsToState(el);
  const double i = el.i_rad, a = el.a_m;

  ReferenceSample out;
  out.t_s = t_s;
  out.t_node_s = sim::NodeTimeEq8(el, omega0_);
  out.u_rad = omega0_ * out.t_node_s;
  out.dlat_rad = DeltaLatExact(i, out.u_rad);
  out.dlon_rad = DeltaLonExact(i, out.u_rad);

  out.paper = PaperAttitude(i, a, out.u_rad);
  out.small.roll_rad = -DeltaRollEq5(DeltaLatSmall(i, out.u_rad), a);
  out.small.pitch_rad = -DeltaPitchEq6(DeltaLonSmall(i, out.u_rad), a);
  out.small.yaw_rad = -DeltaYawEq7(i, out.u_rad);

  // Exact geometric reference.
  const double alpha_s = el.raan_rad + el.argp_rad + sim::TrueToMeanAnomaly(el.nu_rad, el.e);
  const Eigen::Vector3d target = kEarthRadius_m * Eigen::Vector3d(std::cos(alpha_s),
                                                                  std::sin(alpha_s), 0.0);
  const Eigen::Vector3d x = -(target - s.r_m).normalized();
  const Eigen::Vector3d pole = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z = (pole - pole.dot(x) * x).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d body_in_eci;  // columns: body axes in ECI
  body_in_eci.col(0) = x;
  body_in_eci.col(1) = y;
  body_in_eci.col(2) = z;
  const Eigen::Matrix3d C_bo = body_in_eci.transpose() * sim::OrbitFrame(s);
  out.geometric = EulerFromDcm(C_bo);

  // Central difference of the paper's references over 10 s (u advances at ≈ dν/dt).
  const auto paper_at = [&](double t) {
    const sim::OrbitElements e_t = ElementsAt(t);
    return PaperAttitude(e_t.i_rad, e_t.a_m, omega0_ * sim::NodeTimeEq8(e_t, omega0_));
  };
  const Attitude321 plus = paper_at(t_s + kRateHalfStep_s);
  const Attitude321 minus = paper_at(t_s - kRateHalfStep_s);
  const double inv = 1.0 / (2.0 * kRateHalfStep_s);
  out.paper_rate.roll_rad = (plus.roll_rad - minus.roll_rad) * inv;
  out.paper_rate.pitch_rad = (plus.pitch_rad - minus.pitch_rad) * inv;
  out.paper_rate.yaw_rad = (plus.yaw_rad - minus.yaw_rad) * inv;
  return out;
}

}  // namespace tiltops::control
