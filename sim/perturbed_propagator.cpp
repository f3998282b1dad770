// Cowell propagation with Sun, Moon and J2; see sim/perturbed_propagator.hpp.
#include "sim/perturbed_propagator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/secular_drift.hpp"
#include "sim/sun_moon.hpp"

namespace tiltops::sim {
namespace {

Eigen::Vector3d ThirdBody(const Eigen::Vector3d& r, const Eigen::Vector3d& r_b, double mu_b) {
  const Eigen::Vector3d d = r_b - r;
  const double dn = d.norm(), rbn = r_b.norm();
  return mu_b * (d / (dn * dn * dn) - r_b / (rbn * rbn * rbn));
}

struct Deriv {
  Eigen::Vector3d dr, dv;
};

}  // namespace

Eigen::Vector3d CalcPerturbedAcceleration(const Eigen::Vector3d& r, double t_unix_s,
                                          const PerturbationSet& set) {
  const double rn = r.norm();
  Eigen::Vector3d a = -kMuEarth_m3_s2 / (rn * rn * rn) * r;
  const double t_tt = TtSecondsSinceJ2000(t_unix_s);
  if (set.j2) {
    const Eigen::Vector3d p = MeanOfDateFromEme2000(t_tt).transpose() * Eigen::Vector3d::UnitZ();
    const double zp = r.dot(p);
    const double r2 = rn * rn;
    const double k = 1.5 * kJ2 * kMuEarth_m3_s2 * kEarthRadius_m * kEarthRadius_m / (r2 * r2 * rn);
    a -= k * ((1.0 - 5.0 * zp * zp / r2) * r + 2.0 * zp * p);
  }
  if (set.sun) a += ThirdBody(r, SunPositionEme2000(t_tt), kMuSun_m3_s2);
  if (set.moon) a += ThirdBody(r, MoonPositionEme2000(t_tt), kMuMoon_m3_s2);
  return a;
}

CartesianState PropagatePerturbed(const CartesianState& s0, double t0_unix_s, double t1_unix_s,
                                  double step_s, const PerturbationSet& set,
                                  const std::function<void(double, const CartesianState&)>& observe) {
  if (!(step_s > 0.0) || !(t1_unix_s >= t0_unix_s) || !std::isfinite(t1_unix_s - t0_unix_s)) {
    std::ostringstream os;
    os << "PropagatePerturbed: need t1 >= t0 and step > 0, got t0 = " << t0_unix_s
       << ", t1 = " << t1_unix_s << ", step " << step_s << " s";
    throw std::invalid_argument(os.str());
  }
  const auto f = [&](double t, const CartesianState& s) {
    return Deriv{s.v_m_s, CalcPerturbedAcceleration(s.r_m, t, set)};
  };
  const auto add = [](const CartesianState& s, const Deriv& d, double h) {
    return CartesianState{s.r_m + h * d.dr, s.v_m_s + h * d.dv};
  };
  CartesianState s = s0;
  double t = t0_unix_s;
  if (observe) observe(t, s);
  const long steps = static_cast<long>(std::ceil((t1_unix_s - t0_unix_s) / step_s));
  for (long k = 0; k < steps; ++k) {
    const double t_next = (k + 1 == steps) ? t1_unix_s
                                           : t0_unix_s + static_cast<double>(k + 1) * step_s;
    const double h = t_next - t;
    const Deriv k1 = f(t, s);
    const Deriv k2 = f(t + 0.5 * h, add(s, k1, 0.5 * h));
    const Deriv k3 = f(t + 0.5 * h, add(s, k2, 0.5 * h));
    const Deriv k4 = f(t + h, add(s, k3, h));
    s.r_m += h / 6.0 * (k1.dr + 2.0 * k2.dr + 2.0 * k3.dr + k4.dr);
    s.v_m_s += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    t = t_next;
    if (observe) observe(t, s);
  }
  return s;
}

}  // namespace tiltops::sim
