// IESS-412 11-parameter ephemeris: evaluation and least-squares fit (see service/iess412.hpp).
// For a given W the model is linear in its parameters once Δλi (a product of the constant
// latitude amplitudes) is moved to the data side: the latitude is fitted first (4 parameters),
// its Δλi subtracted from the longitude samples, and the longitude fitted (7 parameters).
// W = 360.98564 + LM1 depends on the fitted drift, so the two fits repeat with the new W
// until LM1 stops changing (a fixed point: LM1 is set by the longitude's secular trend, on
// which W has almost no influence; three or four rounds).
#include "service/iess412.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "sim/ephemeris.hpp"
#include "sim/units.hpp"

namespace tiltops::service {
namespace {

constexpr double kDay_s = 86400.0;
constexpr int kMaxIterations = 20;
constexpr double kLm1Converged_deg_day = 1e-12;

double W_rad_day(double lm1_deg_day) { return rad(kIess412EarthRate_deg_day + lm1_deg_day); }

double InclinationTerm(const Iess412Elements& p, double w_t) {
  return kIess412K * (0.5 * (p.LATC * p.LATC - p.LATS * p.LATS) * std::sin(2.0 * w_t) - p.LATC * p.LATS * std::cos(2.0 * w_t));
}

}  // namespace

Iess412Position EvaluateIess412(const Iess412Elements& p, double unix_s) {
  const double t = (unix_s - p.epoch_unix_s) / kDay_s;
  const double w_t = W_rad_day(p.LM1) * t;
  const double c = std::cos(w_t), s = std::sin(w_t);
  Iess412Position out;
  out.lat_deg = (p.LATC + p.LATC1 * t) * c + (p.LATS + p.LATS1 * t) * s;
  out.lon_deg = p.LM0 + p.LM1 * t + p.LM2 * t * t + (p.LONC + p.LONC1 * t) * c + (p.LONS + p.LONS1 * t) * s +
                InclinationTerm(p, w_t);
  return out;
}

Iess412Fit FitIess412(const sim::OrbitParams& orbit, double t0_s, double span_s, double step_s) {
  if (!(step_s > 0.0) || !(span_s > 0.0) || span_s / step_s < 11.0) {
    throw std::invalid_argument("11-parameter fit: the window (" + std::to_string(span_s) + " s) must hold at least 11 steps of " +
                                std::to_string(step_s) + " s");
  }
  const sim::Ephemeris eph(orbit);
  const int n = static_cast<int>(std::floor(span_s / step_s + 1e-9)) + 1;
  std::vector<double> t(static_cast<size_t>(n)), lon(static_cast<size_t>(n)), lat(static_cast<size_t>(n));
  double prev = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<size_t>(k);
    t[i] = k * step_s / kDay_s;
    const sim::SubSatellitePoint p = eph.SubSatelliteAt(t0_s + k * step_s);
    double l = deg(p.lon_rad);
    if (k > 0) l = prev + std::remainder(l - prev, 360.0);  // unwrap across ±180°
    lon[i] = prev = l;
    lat[i] = deg(p.lat_rad);
  }
  Iess412Fit fit;
  Iess412Elements& e = fit.elements;
  e.epoch_unix_s = orbit.epoch_unix_s + t0_s;
  Eigen::MatrixXd A_lat(n, 4), A_lon(n, 7);
  Eigen::VectorXd b_lat(n), b_lon(n);
  for (fit.iterations = 1; fit.iterations <= kMaxIterations; ++fit.iterations) {
    const double w = W_rad_day(e.LM1);
    for (int k = 0; k < n; ++k) {
      const double tk = t[static_cast<size_t>(k)];
      const double c = std::cos(w * tk), s = std::sin(w * tk);
      A_lat.row(k) << c, tk * c, s, tk * s;
      b_lat(k) = lat[static_cast<size_t>(k)];
    }
    const Eigen::VectorXd x_lat = A_lat.colPivHouseholderQr().solve(b_lat);
    e.LATC = x_lat(0), e.LATC1 = x_lat(1), e.LATS = x_lat(2), e.LATS1 = x_lat(3);
    for (int k = 0; k < n; ++k) {
      const double tk = t[static_cast<size_t>(k)];
      const double c = std::cos(w * tk), s = std::sin(w * tk);
      A_lon.row(k) << 1.0, tk, tk * tk, c, tk * c, s, tk * s;
      b_lon(k) = lon[static_cast<size_t>(k)] - InclinationTerm(e, w * tk);
    }
    const Eigen::VectorXd x_lon = A_lon.colPivHouseholderQr().solve(b_lon);
    const double lm1_before = e.LM1;
    e.LM0 = x_lon(0), e.LM1 = x_lon(1), e.LM2 = x_lon(2);
    e.LONC = x_lon(3), e.LONC1 = x_lon(4), e.LONS = x_lon(5), e.LONS1 = x_lon(6);
    if (std::abs(e.LM1 - lm1_before) < kLm1Converged_deg_day) break;
  }
  fit.iterations = std::min(fit.iterations, kMaxIterations);
  // Keep LM0 in (−180, 180]; the unwrapped samples stay consistent with it by whole turns.
  const double turn = e.LM0 - std::remainder(e.LM0, 360.0);
  e.LM0 -= turn;
  for (int k = 0; k < n; ++k) {
    const Iess412Position p = EvaluateIess412(e, e.epoch_unix_s + t[static_cast<size_t>(k)] * kDay_s);
    fit.worst_lon_residual_deg =
        std::max(fit.worst_lon_residual_deg, std::abs(std::remainder(p.lon_deg - lon[static_cast<size_t>(k)], 360.0)));
    fit.worst_lat_residual_deg = std::max(fit.worst_lat_residual_deg, std::abs(p.lat_deg - lat[static_cast<size_t>(k)]));
  }
  fit.samples = n;
  return fit;
}

}  // namespace tiltops::service
