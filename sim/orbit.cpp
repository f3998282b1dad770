// Two-body orbit (paper Sec. II, "Computation of Satellite Position").
//   n = √(μ/a³);  Kepler: M = E − e sin E;  tan(ν/2) = √((1+e)/(1−e)) tan(E/2)
//   perifocal: r = p/(1 + e cos ν) (cos ν, sin ν, 0),  v = √(μ/p) (−sin ν, e + cos ν, 0)
//   ECI = R3(−Ω) R1(−i) R3(−ω) · perifocal  (3-1-3 rotation by Ω, i, ω)
//   Eq. 8: t = (ω + ν)/ω0, the elapsed time from the ascending node of a near-circular orbit.
//   ν from E: ν = E + 2 atan(β sin E / (1 − β cos E)), β = e/(1 + √(1 − e²)) (the half-angle
//   formula without its quadrants). For e < 0.05, E = M + δ with δ by Newton from one sincos
//   of M and the series of sin δ, cos δ (SolveKepler).
//
// StateToElements works in the node frame (node line, in-plane normal to it, orbit normal):
// the argument of latitude u = ω + ν is measured directly from the node line, and ω from
// the eccentricity vector, so a near-circular orbit (e = 7e-5) keeps ω + ν exact even where
// ω and ν alone are poorly conditioned; for a near-equatorial orbit the node line falls
// back to the ECI x axis.
#include "sim/orbit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tiltops::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// Below these the node line / the perigee are undefined: Ω = 0 (node on ECI x) and ω = 0.
constexpr double kSinIEquatorial = 1e-12;
constexpr double kECircular = 1e-12;

double WrapTwoPi(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0.0) y += kTwoPi;
  if (y >= kTwoPi) y = 0.0;  // −tiny + 2π rounds to 2π
  return y;
}

// The shortest text that reads back as x (fmt, as std::to_chars).
std::string Fmt(double x) { return fmt::format("{}", x); }

void CheckElliptic(const char* where, double a_m, double e) {
  if (!(a_m > 0.0) || !std::isfinite(a_m)) {
    throw std::invalid_argument(std::string(where) + ": semimajor axis must be > 0 m, got " +
                                Fmt(a_m));
  }
  if (!(e >= 0.0 && e < 1.0)) {
    throw std::invalid_argument(std::string(where) +
                                ": eccentricity must be in [0, 1) (elliptic orbit), got " + Fmt(e));
  }
}

void CheckMu(const char* where, double mu) {
  if (!(mu > 0.0) || !std::isfinite(mu)) {
    throw std::invalid_argument(std::string(where) + ": mu must be > 0, got " + Fmt(mu));
  }
}

// Active rotation of a vector about the ECI z / x axis by angle a.
Eigen::Matrix3d RotZ(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0;
  return m;
}
Eigen::Matrix3d RotX(double a) {
  Eigen::Matrix3d m;
  m << 1.0, 0.0, 0.0, 0.0, std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a);
  return m;
}

}  // namespace

double MeanMotion(double a_m, double mu) {
  if (!(a_m > 0.0)) {
    throw std::invalid_argument("MeanMotion: semimajor axis must be > 0 m, got " + Fmt(a_m));
  }
  CheckMu("MeanMotion", mu);
  return std::sqrt(mu / (a_m * a_m * a_m));
}

double TrueToMeanAnomaly(double nu_rad, double e) {
  CheckElliptic("TrueToMeanAnomaly", 1.0, e);
  // E from ν without the tan(ν/2) singularity at ν = π.
  const double E = std::atan2(std::sqrt(1.0 - e * e) * std::sin(nu_rad), e + std::cos(nu_rad));
  return WrapTwoPi(E - e * std::sin(E));
}

namespace {

// Below this eccentricity (every geostationary orbit: e ≈ 1e-4) Kepler's equation is solved
// for δ = E − M with one sincos of M: sin δ and cos δ come from their series (|δ| ≤ e/(1−e)
// < 0.053, so the terms kept reach below 1e-20), and sin E, cos E by the addition theorem.
// Above it, the bracketed Newton iteration on E. Both stop at the same tolerance.
constexpr double kSeriesMaxE = 0.05;

void SinCosSmall(double d, double& s, double& c) {
  const double d2 = d * d;
  s = d * (1.0 + d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 * (1.0 / 362880 + d2 * (-1.0 / 39916800))))));
  c = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320 + d2 * (-1.0 / 3628800 + d2 * (1.0 / 479001600))))));
}

// E on M ∈ (−π, π] (M itself wrapped by the caller).
EccentricAnomaly SolveKeplerWrapped(double M, double e) {
  EccentricAnomaly out;
  const double tol_scale = 4.0 * std::numeric_limits<double>::epsilon();
  if (e < kSeriesMaxE) {
    const double sM = std::sin(M), cM = std::cos(M);
    double d = e * sM / (1.0 - e * cM);  // the first Newton step from δ = 0
    double sd = 0.0, cd = 1.0;
    for (int k = 0; k < 20; ++k) {
      SinCosSmall(d, sd, cd);
      const double sE = sM * cd + cM * sd, cE = cM * cd - sM * sd;
      const double step = (d - e * sE) / (1.0 - e * cE);
      d -= step;
      if (std::abs(step) <= tol_scale * std::max(1.0, std::abs(M + d))) break;
    }
    SinCosSmall(d, sd, cd);
    out.E = M + d;
    out.sin_E = sM * cd + cM * sd;
    out.cos_E = cM * cd - sM * sd;
    return out;
  }
  // The start E0 = M + 0.85 e sign(sin M) (Danby) converges for every e < 1, and
  // f(E) = E − e sin E − M is monotone, so Newton steps are bounded by a bisection bracket
  // [−π, π] that keeps it safe near e → 1.
  double lo = -kPi, hi = kPi;
  double E = M + 0.85 * e * (std::sin(M) >= 0.0 ? 1.0 : -1.0);
  if (E <= lo || E >= hi) E = M;
  for (int k = 0; k < 100; ++k) {
    const double f = E - e * std::sin(E) - M;
    if (f > 0.0) hi = E; else lo = E;
    const double fp = 1.0 - e * std::cos(E);
    double E_next = E - f / fp;
    if (!(E_next > lo && E_next < hi)) E_next = 0.5 * (lo + hi);
    const double step = std::abs(E_next - E);
    E = E_next;
    if (step <= tol_scale * std::max(1.0, std::abs(E))) break;
  }
  out.E = E;
  out.sin_E = std::sin(E);
  out.cos_E = std::cos(E);
  return out;
}

// ν from E: ν = E + 2 atan(β sin E / (1 − β cos E)), β = e / (1 + √(1 − e²)): the
// half-angle formula without its quadrant bookkeeping, and exact at e = 0.
double TrueFromEccentric(const EccentricAnomaly& a, double e, double beta) {
  if (e == 0.0) return WrapTwoPi(a.E);
  return WrapTwoPi(a.E + 2.0 * std::atan(beta * a.sin_E / (1.0 - beta * a.cos_E)));
}

double Beta(double e) { return e / (1.0 + std::sqrt(1.0 - e * e)); }

}  // namespace

EccentricAnomaly SolveKepler(double M_rad, double e) {
  CheckElliptic("SolveKepler", 1.0, e);
  if (!std::isfinite(M_rad)) {
    throw std::invalid_argument("SolveKepler: mean anomaly must be finite, got " + Fmt(M_rad));
  }
  double M = WrapTwoPi(M_rad);
  if (M > kPi) M -= kTwoPi;
  return SolveKeplerWrapped(M, e);
}

double MeanToTrueAnomaly(double M_rad, double e) {
  CheckElliptic("MeanToTrueAnomaly", 1.0, e);
  if (!std::isfinite(M_rad)) {
    throw std::invalid_argument("MeanToTrueAnomaly: mean anomaly must be finite, got " +
                                Fmt(M_rad));
  }
  double M = WrapTwoPi(M_rad);
  if (M > kPi) M -= kTwoPi;
  return TrueFromEccentric(SolveKeplerWrapped(M, e), e, Beta(e));
}

CartesianState ElementsToState(const OrbitElements& el, double mu) {
  CheckElliptic("ElementsToState", el.a_m, el.e);
  CheckMu("ElementsToState", mu);
  const double p = el.a_m * (1.0 - el.e * el.e);
  const double c = std::cos(el.nu_rad), s = std::sin(el.nu_rad);
  const double r = p / (1.0 + el.e * c);
  const double vk = std::sqrt(mu / p);
  const Eigen::Vector3d r_pf(r * c, r * s, 0.0);
  const Eigen::Vector3d v_pf(-vk * s, vk * (el.e + c), 0.0);
  const Eigen::Matrix3d Q = RotZ(el.raan_rad) * RotX(el.i_rad) * RotZ(el.argp_rad);
  return CartesianState{Q * r_pf, Q * v_pf};
}

OrbitElements StateToElements(const CartesianState& s, double mu) {
  CheckMu("StateToElements", mu);
  const Eigen::Vector3d& r = s.r_m;
  const Eigen::Vector3d& v = s.v_m_s;
  const double r_norm = r.norm();
  if (!(r_norm > 0.0) || !r.allFinite() || !v.allFinite()) {
    throw std::invalid_argument("StateToElements: position must be finite and non-zero, got |r| = " +
                                Fmt(r_norm) + " m");
  }
  const Eigen::Vector3d h = r.cross(v);
  const double h_norm = h.norm();
  if (!(h_norm > 1e-12 * r_norm * v.norm())) {
    throw std::invalid_argument(
        "StateToElements: degenerate state (velocity parallel to position, or zero): no orbit "
        "plane, |r x v| = " + Fmt(h_norm) + " m^2/s");
  }
  const double inv_a = 2.0 / r_norm - v.squaredNorm() / mu;  // vis-viva
  // Parabolic within rounding counts as non-elliptic.
  if (!(inv_a > 8.0 * std::numeric_limits<double>::epsilon() * 2.0 / r_norm)) {
    throw std::invalid_argument("StateToElements: state is not elliptic (specific energy >= 0, "
                                "1/a = " + Fmt(inv_a) + " 1/m); expected e < 1");
  }
  const Eigen::Vector3d e_vec = v.cross(h) / mu - r / r_norm;
  const double e = e_vec.norm();
  if (!(e < 1.0)) {
    throw std::invalid_argument("StateToElements: eccentricity must be < 1, got " + Fmt(e));
  }

  OrbitElements el;
  el.a_m = 1.0 / inv_a;
  el.e = e;
  const Eigen::Vector3d w = h / h_norm;
  const double sin_i = std::hypot(w.x(), w.y());
  el.i_rad = std::atan2(sin_i, w.z());

  // Node frame: p_node along the ascending node line, q_node = w × p_node in the plane.
  Eigen::Vector3d p_node(1.0, 0.0, 0.0);
  if (sin_i > kSinIEquatorial) {
    el.raan_rad = WrapTwoPi(std::atan2(w.x(), -w.y()));
    p_node = Eigen::Vector3d(std::cos(el.raan_rad), std::sin(el.raan_rad), 0.0);
  } else {
    el.raan_rad = 0.0;
  }
  const Eigen::Vector3d q_node = w.cross(p_node);
  const double u = std::atan2(r.dot(q_node), r.dot(p_node));  // argument of latitude ω + ν
  if (e > kECircular) {
    el.argp_rad = WrapTwoPi(std::atan2(e_vec.dot(q_node), e_vec.dot(p_node)));
  } else {
    el.argp_rad = 0.0;
  }
  el.nu_rad = WrapTwoPi(u - el.argp_rad);
  return el;
}

OrbitElements PropagateElements(const OrbitElements& el, double dt_s, double mu) {
  CheckElliptic("PropagateElements", el.a_m, el.e);
  if (!std::isfinite(dt_s)) {
    throw std::invalid_argument("PropagateElements: dt must be finite, got " + Fmt(dt_s));
  }
  const double n = MeanMotion(el.a_m, mu);
  // Reduce n·dt modulo 2π before adding so long spans keep the mean anomaly's precision.
  const double M = TrueToMeanAnomaly(el.nu_rad, el.e) + std::fmod(n * dt_s, kTwoPi);
  OrbitElements out = el;
  out.nu_rad = MeanToTrueAnomaly(M, el.e);
  return out;
}

KeplerOrbit::KeplerOrbit(const OrbitElements& el, double mu) : el_(el), mu_(mu) {
  CheckElliptic("KeplerOrbit", el.a_m, el.e);
  CheckMu("KeplerOrbit", mu);
  n_ = MeanMotion(el.a_m, mu);
  M0_ = TrueToMeanAnomaly(el.nu_rad, el.e);
  beta_ = Beta(el.e);
  root_ = std::sqrt(1.0 - el.e * el.e);
  const Eigen::Matrix3d Q = RotZ(el.raan_rad) * RotX(el.i_rad) * RotZ(el.argp_rad);
  P_ = Q.col(0);
  Qv_ = Q.col(1);
}

EccentricAnomaly KeplerOrbit::Solve(double dt_s) const {
  if (!std::isfinite(dt_s)) {
    throw std::invalid_argument("KeplerOrbit: dt must be finite, got " + Fmt(dt_s));
  }
  // As PropagateElements: n·dt reduced modulo 2π before it is added.
  double M = WrapTwoPi(M0_ + std::fmod(n_ * dt_s, kTwoPi));
  if (M > kPi) M -= kTwoPi;
  return SolveKeplerWrapped(M, el_.e);
}

OrbitElements KeplerOrbit::ElementsAt(double dt_s) const {
  OrbitElements out = el_;
  out.nu_rad = TrueFromEccentric(Solve(dt_s), el_.e, beta_);
  return out;
}

CartesianState KeplerOrbit::StateFrom(const EccentricAnomaly& E) const {
  // Perifocal from E: r = a (cos E − e, √(1−e²) sin E),  v = √(μa)/r (−sin E, √(1−e²) cos E).
  const double a = el_.a_m;
  const double r = a * (1.0 - el_.e * E.cos_E);
  const double x = a * (E.cos_E - el_.e), y = a * root_ * E.sin_E;
  const double k = std::sqrt(mu_ * a) / r;
  const double vx = -k * E.sin_E, vy = k * root_ * E.cos_E;
  return CartesianState{x * P_ + y * Qv_, vx * P_ + vy * Qv_};
}

CartesianState KeplerOrbit::StateAt(double dt_s) const { return StateFrom(Solve(dt_s)); }

KeplerOrbit::Sample KeplerOrbit::At(double dt_s) const {
  const EccentricAnomaly E = Solve(dt_s);
  Sample s{el_, StateFrom(E)};
  s.elements.nu_rad = TrueFromEccentric(E, el_.e, beta_);
  return s;
}

Eigen::Matrix3d OrbitFrame(const CartesianState& s) {
  const Eigen::Vector3d h = s.r_m.cross(s.v_m_s);
  if (!(s.r_m.norm() > 0.0) || !(h.norm() > 0.0)) {
    throw std::invalid_argument("OrbitFrame: degenerate state (r = 0 or v parallel to r)");
  }
  Eigen::Matrix3d O;
  O.col(0) = s.r_m.normalized();
  O.col(2) = h.normalized();
  O.col(1) = O.col(2).cross(O.col(0));
  return O;
}

double NodeTimeEq8(const OrbitElements& el, double omega0_rad_s) {
  if (!(omega0_rad_s > 0.0)) {
    throw std::invalid_argument("NodeTimeEq8: omega0 must be > 0 rad/s, got " + Fmt(omega0_rad_s));
  }
  return WrapTwoPi(el.argp_rad + el.nu_rad) / omega0_rad_s;
}

}  // namespace tiltops::sim
