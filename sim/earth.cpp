// The Earth's figure and the look angles (see sim/earth.hpp).
//   WGS-84:         N = a/√(1 − e² sin² φ),  r = ((N + h) cos φ cos λ, (N + h) cos φ sin λ, (N(1 − e²) + h) sin φ)
//   Look angles:    ENU of (r_sat − r_stn) at the station; az = atan2(E, N), el = asin(U/ρ).
#include "sim/earth.hpp"

#include <cmath>

#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

double WrapTwoPi(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0.0) y += kTwoPi;
  if (y >= kTwoPi) y = 0.0;
  return y;
}

}  // namespace

Eigen::Vector3d GeodeticToEcef(double lat_rad, double lon_rad, double alt_m) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double N = kWgs84A_m / std::sqrt(1.0 - kWgs84E2 * sl * sl);
  return {(N + alt_m) * cl * std::cos(lon_rad), (N + alt_m) * cl * std::sin(lon_rad),
          (N * (1.0 - kWgs84E2) + alt_m) * sl};
}

void SurfaceLatLon(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad) {
  lon_rad = std::atan2(r.y(), r.x());
  lat_rad = std::atan2(r.z(), std::hypot(r.x(), r.y()) * (1.0 - kWgs84E2));
}

void EcefToGeodetic(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad, double& alt_m) {
  const double p = std::hypot(r.x(), r.y());
  double lat = 0.0;
  SurfaceLatLon(r, lat, lon_rad);  // the surface point's latitude: the iteration's start
  double sl = 0.0, cl = 0.0;
  bool have_trig = false;  // sl, cl are of lat (the last step did not move it: ~99 % of calls)
  for (int it = 0; it < 20; ++it) {
    sl = std::sin(lat);
    cl = std::cos(lat);
    const double N = kWgs84A_m / std::sqrt(1.0 - kWgs84E2 * sl * sl);
    const double h = p * cl + r.z() * sl - kWgs84A_m * std::sqrt(1.0 - kWgs84E2 * sl * sl);
    const double next = std::atan2(r.z(), p * (1.0 - kWgs84E2 * N / (N + h)));
    const bool done = std::abs(next - lat) < 1e-14;
    have_trig = next == lat;
    lat = next;
    if (done) break;
  }
  if (!have_trig) {
    sl = std::sin(lat);
    cl = std::cos(lat);
  }
  lat_rad = lat;
  alt_m = p * cl + r.z() * sl - kWgs84A_m * std::sqrt(1.0 - kWgs84E2 * sl * sl);
}

TopocentricFrame MakeTopocentricFrame(double lat_rad, double lon_rad, double alt_m) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  TopocentricFrame f;
  f.origin_ecef = GeodeticToEcef(lat_rad, lon_rad, alt_m);
  f.east = Eigen::Vector3d(-so, co, 0.0);
  f.north = Eigen::Vector3d(-sl * co, -sl * so, cl);
  f.up = Eigen::Vector3d(cl * co, cl * so, sl);
  return f;
}

AzElRange LookAngles(const TopocentricFrame& station, const Eigen::Vector3d& sat_ecef) {
  const Eigen::Vector3d rho = sat_ecef - station.origin_ecef;
  const double e = rho.dot(station.east), n = rho.dot(station.north), u = rho.dot(station.up);
  AzElRange out;
  out.range_m = rho.norm();
  out.az_rad = WrapTwoPi(std::atan2(e, n));
  out.el_rad = std::atan2(u, std::hypot(e, n));
  return out;
}

AzElRange LookAngles(double lat_rad, double lon_rad, double alt_m, const Eigen::Vector3d& sat_ecef) {
  return LookAngles(MakeTopocentricFrame(lat_rad, lon_rad, alt_m), sat_ecef);
}

double ParseIsoUtc(const std::string& s) { return util::ParseUtc(s); }

std::string FormatIsoUtc(double unix_s) { return util::FormatUtc(std::round(unix_s)); }

}  // namespace tiltops::sim
