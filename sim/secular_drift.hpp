// Secular drift of a geostationary orbit over weeks to years (the GEO handbooks' model).
//
// Inclination vector. The orbit normal w (unit, EME2000) of a near-circular orbit of radius a
// turns under the orbit-averaged (ring) quadrupole torque of each third body b at geocentric
// direction u_b and distance r_b — the Gaussian-ring form of the averaged third-body
// potential <R> = μ_b a²/r_b³ (1/4 − 3/4 (w·u_b)²), exact in the inclination:
//     dw/dt = −3 μ_b /(2 n r_b³) (w·u_b) (w × u_b)
// evaluated with the Sun and Moon of the low-precision ephemeris (sim/sun_moon.hpp) at the
// actual time (so the Moon's 18.6-year node cycle, the semi-monthly and semi-annual terms are
// all in; averaged over them it is Soop's "Handbook of Geostationary Orbits" Ch. 4 drift
// toward right ascension ≈ 90°, 0.75–0.95°/year). J2 turns w about the Earth's pole p (the
// mean pole of date, IAU 2006 precession, sim/earth_orientation):
//     dw/dt = −3/2 n J2 (re/a)² (w·p) (p × w)        (nodal regression ≈ 4.9°/year at GEO)
// Integrated by fixed-step RK4 (12 h) and renormalized.
//
// Longitude. The Earth's triaxiality (J22 = √(C22² + S22²), λ22 = ½ atan2(S22, C22) =
// −14.93°) accelerates a geostationary satellite at longitude λ by
//     λ̈ = 18 n² (re/a)² J22 sin 2(λ − λ22)
// (stable points 75.1° E and 255.1° E; |λ̈| ≤ 1.7e-3 °/day²). Kept on station, the
// east–west ΔV per year is a |λ̈| / 3 · (1 year).
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace tiltops::sim {

inline constexpr double kJ2 = 1.08262668e-3;
inline constexpr double kC22 = 1.5744e-6;
inline constexpr double kS22 = -0.9039e-6;

struct SecularTerms {
  bool sun = true;
  bool moon = true;
  bool j2 = true;
};

// dw/dt (rad/s) at UTC Unix time t for an orbit of semimajor axis a.
Eigen::Vector3d CalcOrbitNormalRate(const Eigen::Vector3d& w, double t_unix_s, double a_m,
                                    const SecularTerms& terms = {});

// Unit orbit normal from inclination and node, and back, in one frame:
// w = (sin i sin Ω, −sin i cos Ω, cos i).
Eigen::Vector3d OrbitNormal(double i_rad, double raan_rad);
void InclinationAndNode(const Eigen::Vector3d& w, double& i_rad, double& raan_rad);
// The normal expressed in the mean equator and equinox of date (w_date = P w_J2000).
Eigen::Vector3d NormalOfDate(const Eigen::Vector3d& w_eme2000, double t_unix_s);

struct SecularSample {
  double t_unix_s = 0.0;
  Eigen::Vector3d w;  // EME2000
};

// One RK4 step of dw/dt from (t, w) over h seconds, renormalized.
Eigen::Vector3d StepOrbitNormal(const Eigen::Vector3d& w, double t_unix_s, double h_s, double a_m,
                                const SecularTerms& terms = {});

// Samples every output_step_s from t0 to t1 (inclusive of both ends), RK4 at step_s.
std::vector<SecularSample> PropagateOrbitNormal(const Eigen::Vector3d& w0, double t0_unix_s,
                                                double t1_unix_s, double a_m,
                                                double output_step_s = 86400.0,
                                                const SecularTerms& terms = {},
                                                double step_s = 43200.0);

// Triaxiality longitude acceleration (rad/s²) at geographic longitude λ (east, rad).
double CalcTriaxialityLongitudeAccel(double lon_rad, double a_m);
// East–west station-keeping ΔV per year (m/s) to hold longitude λ.
double CalcEastWestDeltaVPerYear(double lon_rad, double a_m);

}  // namespace tiltops::sim
