// Where the satellite is over the rotating Earth: the two-body orbit of sim/orbit (in the
// mean equator and equinox of the epoch, OrbitParams::elements) rotated into the ITRS by
// sim/earth_orientation (IAU 2006/2000A, UT1 = UTC + DUT1, polar motion if given).
// Sub-satellite latitude/longitude are geocentric (the convention of the IESS-412
// 11-parameter ephemeris and of the paper's δlat, δlon of Eqs. 1–2).
//   mean longitude λm: the ITRS longitude of the point on the mean equator of the epoch at
//   right ascension Ω + ω + M (the equatorial slot the inclined orbit librates about: what a
//   slot check compares with orbit.slot_lon_deg).
#pragma once

#include <Eigen/Dense>

#include "sim/earth_orientation.hpp"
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
  explicit Ephemeris(const OrbitParams& orbit)
      : orbit_(orbit), kepler_(orbit.elements), earth_(orbit.epoch_utc, orbit.epoch_unix_s, orbit.eop) {}

  // t_s: SI seconds since the scenario epoch. EciAt: the simulator's inertial frame.
  CartesianState EciAt(double t_s) const { return kepler_.StateAt(t_s); }
  Eigen::Vector3d EcefAt(double t_s) const { return earth_.ItrsFromInertial(t_s) * EciAt(t_s).r_m; }
  SubSatellitePoint SubSatelliteAt(double t_s) const;
  double MeanLongitudeRad(double t_s) const;  // (−π, π]
  // The UTC (Unix) time t_s after the epoch (leap seconds counted).
  double unix_at(double t_s) const { return earth_.unix_utc_at(t_s); }
  // r_ITRS = ItrsFromInertial(t) r_inertial.
  Eigen::Matrix3d ItrsFromInertial(double t_s) const { return earth_.ItrsFromInertial(t_s); }
  const EarthOrientation& earth() const { return earth_; }

 private:
  OrbitParams orbit_;
  KeplerOrbit kepler_;
  EarthOrientation earth_;
};

// The slot check of a scenario: |λm(epoch) − slot| (wrapped), rad.
double SlotMismatchRad(const OrbitParams& orbit, double slot_lon_rad);

}  // namespace tiltops::sim
