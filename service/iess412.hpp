// The Intelsat 11-parameter ephemeris (IESS-412) that earth-station antenna control units
// take for program tracking, fitted by least squares to the project's own ephemeris.
// The formulas as IESS-412 Rev. 2 gives them (ITU-R S.1525 carries the same set; Intelsat's
// own calculator, AGI STK's 11-parameter propagator and Orekit's IntelsatElevenElements
// implement this form), t in days since the epoch, angles in degrees:
//   W    = 360.98564 + LM1  deg/day: the satellite's own rate (the Earth's sidereal rate plus
//          the drift), not the Earth's alone: the daily terms turn with the satellite, and a
//          set fitted with the Earth's rate is read by an ACU with a phase error of LM1·t
//          (0.25° after 7 days at −0.035°/day: 0.008° in latitude at i = 2°).
//   λ(t) = LM0 + LM1 t + LM2 t² + (LONC + LONC1 t) cos Wt + (LONS + LONS1 t) sin Wt + Δλi
//   Δλi  = K [½ (LATC² − LATS²) sin 2Wt − LATC·LATS cos 2Wt],  K = π/360
//   θ(t) = (LATC + LATC1 t) cos Wt + (LATS + LATS1 t) sin Wt
// Δλi is the twice-daily longitude libration of an inclined orbit, −(i²/4) sin 2u (the
// paper's Eq. 4), written in the constant latitude amplitudes (the standard leaves LATC1 and
// LATS1 out of it); without it an i = 2° orbit is off by up to 0.0175° twice a day.
// East longitude, geocentric latitude.
#pragma once

#include <string>

#include "sim/scenario.hpp"

namespace tiltops::service {

inline constexpr double kIess412EarthRate_deg_day = 360.98564;  // IESS-412's sidereal rate
inline constexpr double kIess412K = 3.14159265358979323846 / 360.0;

struct Iess412Elements {
  double epoch_unix_s = 0.0;
  double LM0 = 0.0, LM1 = 0.0, LM2 = 0.0;             // deg, deg/day, deg/day²
  double LONC = 0.0, LONC1 = 0.0, LONS = 0.0, LONS1 = 0.0;  // deg, deg/day
  double LATC = 0.0, LATC1 = 0.0, LATS = 0.0, LATS1 = 0.0;  // deg, deg/day
};

struct Iess412Position {
  double lon_deg = 0.0;  // east, unwrapped (LM0 + ... may leave [−180, 180))
  double lat_deg = 0.0;
};

Iess412Position EvaluateIess412(const Iess412Elements& p, double unix_s);

struct Iess412Fit {
  Iess412Elements elements;
  double worst_lon_residual_deg = 0.0;  // over the fitted samples
  double worst_lat_residual_deg = 0.0;
  int samples = 0;
  int iterations = 0;  // of the fixed point in LM1 (W depends on it)
};

// Least-squares fit to the scenario's ephemeris sampled every step_s over [t0_s, t0_s + span_s]
// (scenario time); the epoch is the scenario epoch + t0_s. Throws std::invalid_argument for a
// span or step that leaves fewer samples than parameters.
Iess412Fit FitIess412(const sim::OrbitParams& orbit, double t0_s, double span_s, double step_s);

}  // namespace tiltops::service
