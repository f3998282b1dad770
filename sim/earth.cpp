// The rotating Earth (see sim/earth.hpp for the model and what it neglects).
//   GMST IAU 1982:  θ = 67310.54841 s + (876600 h + 8640184.812866 s) T + 0.093104 s T² − 6.2e-6 s T³
//   ERA IAU 2000:   θ = 2π (0.7790572732640 + 1.00273781191135448 Du)
//   WGS-84:         N = a/√(1 − e² sin² φ),  r = ((N + h) cos φ cos λ, (N + h) cos φ sin λ, (N(1 − e²) + h) sin φ)
//   Look angles:    ENU of (r_sat − r_stn) at the station; az = atan2(E, N), el = asin(U/ρ).
#include "sim/earth.hpp"

#include <cmath>

#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kUnixJd0 = 2440587.5;      // JD of 1970-01-01T00:00:00Z
constexpr double kJ2000Unix_s = 946728000;  // 2000-01-01T12:00:00Z = JD 2451545.0
constexpr double kDay_s = 86400.0;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

double WrapTwoPi(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0.0) y += kTwoPi;
  if (y >= kTwoPi) y = 0.0;
  return y;
}

}  // namespace

double JulianDateFromUnix(double unix_s) { return kUnixJd0 + unix_s / kDay_s; }

double GmstIau82Rad(double unix_s) {
  // Days from J2000 computed from the Unix time directly (not from a JD near 2.46e6) keeps
  // ~1e-10 day of resolution. 876600 h · T = 86400 s · Du: whole turns drop out of the fmod.
  const double du = (unix_s - kJ2000Unix_s) / kDay_s;
  const double T = du / 36525.0;
  const double frac_day = du - std::floor(du);
  const double theta_s = 67310.54841 + kDay_s * frac_day + 8640184.812866 * T + 0.093104 * T * T -
                         6.2e-6 * T * T * T;
  return WrapTwoPi(theta_s * (kTwoPi / kDay_s));
}

double EarthRotationAngleRad(double unix_s) {
  const double du = (unix_s - kJ2000Unix_s) / kDay_s;
  // 1.00273781191135448 Du = Du + 0.00273781191135448 Du; the whole days are whole turns.
  const double frac = (du - std::floor(du)) + 0.7790572732640 + 0.00273781191135448 * du;
  return WrapTwoPi(kTwoPi * frac);
}

Eigen::Matrix3d EciToEcef(double unix_s) {
  const double g = GmstIau82Rad(unix_s);
  const double c = std::cos(g), s = std::sin(g);
  Eigen::Matrix3d m;
  m << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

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
