// The satellite over the rotating Earth (see sim/ephemeris.hpp).
//   r_ITRS = M(t) r_inertial (sim/earth_orientation);  lat = atan2(z, √(x² + y²)), lon = atan2(y, x)
//   λm = lon of M(t) (cos l, sin l, 0), l = Ω + ω + M
#include "sim/ephemeris.hpp"

#include <cmath>

#include "sim/units.hpp"

namespace tiltops::sim {

SubSatellitePoint Ephemeris::SubSatelliteAt(double t_s) const {
  const Eigen::Vector3d r = EcefAt(t_s);
  return {std::atan2(r.z(), std::hypot(r.x(), r.y())), std::atan2(r.y(), r.x()), r.norm()};
}

double Ephemeris::MeanLongitudeRad(double t_s) const {
  const OrbitElements el = PropagateElements(orbit_.elements, t_s);
  const double l = el.raan_rad + el.argp_rad + TrueToMeanAnomaly(el.nu_rad, el.e);
  const Eigen::Vector3d r = earth_.ItrsFromInertial(t_s) * Eigen::Vector3d(std::cos(l), std::sin(l), 0.0);
  return std::atan2(r.y(), r.x());
}

double SlotMismatchRad(const OrbitParams& orbit, double slot_lon_rad) {
  return std::abs(std::remainder(Ephemeris(orbit).MeanLongitudeRad(0.0) - slot_lon_rad, 2.0 * kPi));
}

}  // namespace tiltops::sim
