// Low-precision Sun and Moon ephemerides (Montenbruck & Gill, "Satellite Orbits", 2000,
// Sec. 3.3.2; the same series as the Astronomical Almanac's low-precision formulas), in the
// mean equator and equinox of J2000 (EME2000), metres. Accuracy: Sun ≈ 0.1–1′ in longitude,
// Moon ≈ several arcminutes and ~ 500 km in distance: enough for the secular third-body
// drift of a GEO orbit (the torque depends on the directions and r⁻³).
//
//   Sun:  M = 357.5256° + 35999.049° T,  λ = 282.9400° + 0.3236° T + M + 6892″ sin M + 72″ sin 2M,
//         r = (149.619 − 2.499 cos M − 0.021 cos 2M)·10⁶ km, β = 0.
//   Moon: mean arguments L0, l, l′, F, D (T in Julian centuries of TT from J2000; L0 loses
//         1.3972° T so that λ refers to the J2000 equinox); λ, β, r from the 14/8/9-term
//         series of M&G Eq. 3.47–3.49.
//   Ecliptic → EME2000: rotation by −ε about x, ε = 23.43929111°.
#pragma once

#include <Eigen/Dense>

#include "sim/earth_orientation.hpp"

namespace tiltops::sim {

inline constexpr double kMuSun_m3_s2 = 1.32712440018e20;
inline constexpr double kMuMoon_m3_s2 = 4.9028000661e12;
// t: TT seconds since J2000 (sim/earth_orientation's TtSecondsSinceJ2000 of a UTC time).
// Geocentric positions in EME2000, m; t in TT seconds since J2000.
Eigen::Vector3d SunPositionEme2000(double t_tt_s);
Eigen::Vector3d MoonPositionEme2000(double t_tt_s);

}  // namespace tiltops::sim
