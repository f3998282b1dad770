// The Earth's figure and the view from the ground: the WGS-84 ellipsoid, geodetic <-> ITRS
// (ECEF) and the look angles from a ground station. Time scales and the rotation between the
// inertial frame and the ITRS are sim/earth_orientation's (IAU 2006/2000A on ERFA); nothing
// here rotates the Earth.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace tiltops::sim {

// WGS-84 defining constants.
inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

// WGS-84 geodetic latitude/longitude (rad) and ellipsoidal height (m) <-> ECEF (m).
Eigen::Vector3d GeodeticToEcef(double lat_rad, double lon_rad, double alt_m);
// Iterates the height-form (h = p cos φ + z sin φ − a √(1 − e² sin² φ)), well conditioned at
// the poles and the equator alike; converges to < 1e-12 rad. lon in (−π, π].
void EcefToGeodetic(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad, double& alt_m);
// The same latitude and longitude for a point on the ellipsoid (h = 0), in closed form:
// there p = N cos φ and z = N (1 − e²) sin φ, so tan φ = z / ((1 − e²) p). For a beam's
// intercept with the ellipsoid (service/service.hpp), which is on it to rounding.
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
