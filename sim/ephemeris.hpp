// Where the satellite is over the rotating Earth: the two-body orbit of sim/orbit rotated into
// ECEF by sim/earth (GMST IAU 1982; UTC as UT1; precession, nutation and polar motion
// neglected). Sub-satellite latitude/longitude are geocentric (the convention of the
// IESS-412 11-parameter ephemeris and of the paper's δlat, δlon of Eqs. 1–2).
//   mean longitude λm = Ω + ω + M − GMST: the longitude of the equatorial slot the inclined
//   orbit librates about (what a slot check compares with orbit.slot_lon_deg).
#pragma once

#include <Eigen/Dense>

#include "sim/orbit.hpp"
#include "sim/scenario.hpp"

namespace tiltops::sim {

struct SubSatellitePoint {
  double lat_rad = 0.0;   // geocentric
  double lon_rad = 0.0;   // east, (−π, π]
  double radius_m = 0.0;  // |r|
};

class Ephemeris {
 public:
  explicit Ephemeris(const OrbitParams& orbit) : orbit_(orbit), kepler_(orbit.elements) {}

  // t_s: seconds since the scenario epoch.
  CartesianState EciAt(double t_s) const;
  Eigen::Vector3d EcefAt(double t_s) const;
  SubSatellitePoint SubSatelliteAt(double t_s) const;
  double MeanLongitudeRad(double t_s) const;  // (−π, π]
  double unix_at(double t_s) const { return orbit_.epoch_unix_s + t_s; }

 private:
  OrbitParams orbit_;
  KeplerOrbit kepler_;
};

// The slot check of a scenario: |λm(epoch) − slot| (wrapped), rad.
double SlotMismatchRad(const OrbitParams& orbit, double slot_lon_rad);

}  // namespace tiltops::sim
