// The rotating Earth: time scales, Earth orientation, the WGS-84 ellipsoid and the look
// angles from a ground station. Everything a ground product (a program-track table, a beam
// footprint, a station's pointing loss) needs to turn the ECI orbit into what a customer sees.
//
// Time: UTC is taken as UT1 (|UT1 − UTC| < 0.9 s, i.e. < 0.004° of Earth rotation, below
// every tolerance here). Leap seconds are ignored: a Unix time is a count of 86 400-s days.
// Earth orientation: the ECI frame is the true-of-date-like frame the orbit is given in and
// ECEF is it rotated about z by GMST (IAU 1982). Precession, nutation and polar motion are
// neglected (they move a GEO sub-satellite point by < 0.01° over a day relative to this frame;
// a scenario epoch is chosen in this same model, so the slot longitude is consistent).
#pragma once

#include <string>

#include <Eigen/Dense>

namespace tiltops::sim {

// WGS-84 defining constants.
inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

// Julian date of a Unix time (UTC treated as UT1; JD 2440587.5 is 1970-01-01T00:00:00Z).
double JulianDateFromUnix(double unix_s);

// Greenwich mean sidereal time, IAU 1982 (Aoki et al.; Vallado Eq. 3-47), rad in [0, 2π):
//   θ = 67310.54841 s + (876600 h + 8640184.812866 s) T + 0.093104 s T² − 6.2e-6 s T³,
//   T = (JD_UT1 − 2451545.0)/36525.
double GmstIau82Rad(double unix_s);

// Earth rotation angle, IAU 2000: θ = 2π (0.7790572732640 + 1.00273781191135448 Du),
// Du = JD_UT1 − 2451545.0; rad in [0, 2π).
double EarthRotationAngleRad(double unix_s);

// r_ecef = EciToEcef(t) · r_eci: a rotation about z by GMST (IAU 1982); precession, nutation
// and polar motion neglected (see the banner).
Eigen::Matrix3d EciToEcef(double unix_s);

// WGS-84 geodetic latitude/longitude (rad) and ellipsoidal height (m) <-> ECEF (m).
Eigen::Vector3d GeodeticToEcef(double lat_rad, double lon_rad, double alt_m);
// Iterates the height-form (h = p cos φ + z sin φ − a √(1 − e² sin² φ)), well conditioned at
// the poles and the equator alike; converges to < 1e-12 rad. lon in (−π, π].
void EcefToGeodetic(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad, double& alt_m);
// The same latitude and longitude for a point on the ellipsoid (h = 0), in closed form:
// there p = N cos φ and z = N (1 − e²) sin φ, so tan φ = z / ((1 − e²) p). For a beam's
// intercept with the ellipsoid (control/service.hpp), which is on it to rounding.
void SurfaceLatLon(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad);

// The satellite seen from a station: azimuth from geodetic north through east in [0, 2π),
// elevation above the ellipsoid's tangent plane, slant range.
struct AzElRange {
  double az_rad = 0.0;
  double el_rad = 0.0;
  double range_m = 0.0;
};
AzElRange LookAngles(double lat_rad, double lon_rad, double alt_m, const Eigen::Vector3d& sat_ecef);
// A station's ENU axes and ECEF position, computed once: what LookAngles needs per call
// (a monitor looking from fixed stations every frame keeps one per station).
struct TopocentricFrame {
  Eigen::Vector3d origin_ecef = Eigen::Vector3d::Zero();
  Eigen::Vector3d east = Eigen::Vector3d::UnitX(), north = Eigen::Vector3d::UnitY(), up = Eigen::Vector3d::UnitZ();
};
TopocentricFrame MakeTopocentricFrame(double lat_rad, double lon_rad, double alt_m);
AzElRange LookAngles(const TopocentricFrame& station, const Eigen::Vector3d& sat_ecef);

// "YYYY-MM-DDTHH:MM:SSZ" (proleptic Gregorian, UTC) <-> Unix seconds: util's one UTC grammar
// (util/time_grammar.hpp). ParseIsoUtc throws std::invalid_argument saying what is wrong;
// FormatIsoUtc rounds to the nearest second.
double ParseIsoUtc(const std::string& s);
std::string FormatIsoUtc(double unix_s);

}  // namespace tiltops::sim
