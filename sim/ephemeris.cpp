// The satellite over the rotating Earth (see sim/ephemeris.hpp).
//   r_ecef = R3(GMST) r_eci;  lat = atan2(z, √(x² + y²)), lon = atan2(y, x)
//   λm = Ω + ω + M − GMST
#include "sim/ephemeris.hpp"

#include <cmath>

#include "sim/earth.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {

CartesianState Ephemeris::EciAt(double t_s) const { return kepler_.StateAt(t_s); }

Eigen::Vector3d Ephemeris::EcefAt(double t_s) const {
  return EciToEcef(unix_at(t_s)) * EciAt(t_s).r_m;
}

SubSatellitePoint Ephemeris::SubSatelliteAt(double t_s) const {
  const Eigen::Vector3d r = EcefAt(t_s);
  return {std::atan2(r.z(), std::hypot(r.x(), r.y())), std::atan2(r.y(), r.x()), r.norm()};
}

double Ephemeris::MeanLongitudeRad(double t_s) const {
  const OrbitElements el = PropagateElements(orbit_.elements, t_s);
  const double lm = el.raan_rad + el.argp_rad + TrueToMeanAnomaly(el.nu_rad, el.e) -
                    GmstIau82Rad(unix_at(t_s));
  return std::remainder(lm, 2.0 * kPi);
}

double SlotMismatchRad(const OrbitParams& orbit, double slot_lon_rad) {
  return std::abs(std::remainder(Ephemeris(orbit).MeanLongitudeRad(0.0) - slot_lon_rad, 2.0 * kPi));
}

}  // namespace tiltops::sim
