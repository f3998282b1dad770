// Secular inclination-vector and longitude drift of a GEO orbit; see sim/secular_drift.hpp.
#include "sim/secular_drift.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/orbit.hpp"
#include "sim/sun_moon.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

Eigen::Vector3d ThirdBodyRate(const Eigen::Vector3d& w, const Eigen::Vector3d& r_b, double mu_b,
                              double n) {
  const double rb = r_b.norm();
  const Eigen::Vector3d u = r_b / rb;
  return -(3.0 * mu_b / (2.0 * n * rb * rb * rb)) * w.dot(u) * w.cross(u);
}

constexpr double kJulianYear_s = 365.25 * 86400.0;

}  // namespace

Eigen::Vector3d CalcOrbitNormalRate(const Eigen::Vector3d& w, double t_unix_s, double a_m,
                                    const SecularTerms& terms) {
  const double n = MeanMotion(a_m);
  const double t_tt = TtSecondsSinceJ2000(t_unix_s);
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  if (terms.sun) rate += ThirdBodyRate(w, SunPositionEme2000(t_tt), kMuSun_m3_s2, n);
  if (terms.moon) rate += ThirdBodyRate(w, MoonPositionEme2000(t_tt), kMuMoon_m3_s2, n);
  if (terms.j2) {
    const Eigen::Vector3d p = MeanOfDateFromEme2000(t_tt).transpose() * Eigen::Vector3d::UnitZ();
    const double k = 1.5 * n * kJ2 * (kEarthRadius_m / a_m) * (kEarthRadius_m / a_m);
    rate += -k * w.dot(p) * p.cross(w);
  }
  return rate;
}

Eigen::Vector3d OrbitNormal(double i_rad, double raan_rad) {
  return {std::sin(i_rad) * std::sin(raan_rad), -std::sin(i_rad) * std::cos(raan_rad),
          std::cos(i_rad)};
}

void InclinationAndNode(const Eigen::Vector3d& w, double& i_rad, double& raan_rad) {
  const double s = std::hypot(w.x(), w.y());
  i_rad = std::atan2(s, w.z());
  double raan = s > 0.0 ? std::atan2(w.x(), -w.y()) : 0.0;
  if (raan < 0.0) raan += 2.0 * kPi;
  raan_rad = raan;
}

Eigen::Vector3d NormalOfDate(const Eigen::Vector3d& w_eme2000, double t_unix_s) {
  return MeanOfDateFromEme2000(TtSecondsSinceJ2000(t_unix_s)) * w_eme2000;
}

Eigen::Vector3d StepOrbitNormal(const Eigen::Vector3d& w, double t, double h, double a_m,
                                const SecularTerms& terms) {
  const auto f = [&](double tt, const Eigen::Vector3d& ww) {
    return CalcOrbitNormalRate(ww, tt, a_m, terms);
  };
  const Eigen::Vector3d k1 = f(t, w);
  const Eigen::Vector3d k2 = f(t + 0.5 * h, w + 0.5 * h * k1);
  const Eigen::Vector3d k3 = f(t + 0.5 * h, w + 0.5 * h * k2);
  const Eigen::Vector3d k4 = f(t + h, w + h * k3);
  return (w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).normalized();
}

std::vector<SecularSample> PropagateOrbitNormal(const Eigen::Vector3d& w0, double t0_unix_s,
                                                double t1_unix_s, double a_m,
                                                double output_step_s, const SecularTerms& terms,
                                                double step_s) {
  if (!(t1_unix_s >= t0_unix_s) || !(output_step_s > 0.0) || !(step_s > 0.0) ||
      !std::isfinite(t1_unix_s - t0_unix_s)) {
    std::ostringstream os;
    os << "PropagateOrbitNormal: need t1 >= t0 and positive steps, got t0 = " << t0_unix_s
       << ", t1 = " << t1_unix_s << ", output step " << output_step_s << " s, step " << step_s
       << " s";
    throw std::invalid_argument(os.str());
  }
  std::vector<SecularSample> out;
  Eigen::Vector3d w = w0.normalized();
  double t = t0_unix_s;
  out.push_back({t, w});
  for (long k = 1;; ++k) {
    const double t_out = std::min(t0_unix_s + static_cast<double>(k) * output_step_s, t1_unix_s);
    while (t < t_out) {
      const double h = std::min(step_s, t_out - t);
      w = StepOrbitNormal(w, t, h, a_m, terms);
      t = (h == t_out - t) ? t_out : t + h;
    }
    out.push_back({t, w});
    if (t_out >= t1_unix_s) break;
  }
  return out;
}

double CalcTriaxialityLongitudeAccel(double lon_rad, double a_m) {
  const double n = MeanMotion(a_m);
  const double J22 = std::hypot(kC22, kS22);
  const double lambda22 = 0.5 * std::atan2(kS22, kC22);
  const double q = kEarthRadius_m / a_m;
  return 18.0 * n * n * q * q * J22 * std::sin(2.0 * (lon_rad - lambda22));
}

double CalcEastWestDeltaVPerYear(double lon_rad, double a_m) {
  return a_m * std::abs(CalcTriaxialityLongitudeAccel(lon_rad, a_m)) / 3.0 * kJulianYear_s;
}

}  // namespace tiltops::sim
