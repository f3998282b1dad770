// End of inclined-orbit life: the secular drift of the inclination vector (sim/secular_drift)
// day by day, and what the daily plan (procedures/lib/plan.lua) would need each day.
//
// For each day the plan's rules are applied to that day's mean elements (i, Ω from the
// secular model, a, e, ω, ν of the scenario): the pivot with the momentum on target is
//     γ(t) = ψ̇_ref(t)/ω0 − φ_ref(t)          ≈ ±(1 + k) i,  k = re/(a − re) = 0.178
// sampled every 10 min over a sidereal day; a pair every control.pivot.interval_s moves it
// at (γ(t_j) − γ(t_{j−1}))/(2τ); the wheel momentum follows h = h_nominal − Iz Δθ̇_ref.
// The day is refused when |γ| exceeds the pivot travel, the pair rate exceeds the pivot rate
// limit, or h leaves [h_min, h_max] — the three limits the plan checks.
//
// Reference equator: the Sun/Moon ephemeris and the model are in EME2000; the reference
// attitudes depend on the inclination to the Earth's actual equator, so the plan's
// inclination is taken in the mean equator of date (IAU 2006 precession; nutation's 9″ and
// polar motion neglected) unless of_date = false.
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/secular_drift.hpp"

namespace tiltops::control {

struct ForecastOptions {
  double years = 10.0;
  double step_days = 1.0;
  bool of_date = true;  // inclination to the mean equator of date (else J2000)
  sim::SecularTerms terms;
};

struct ForecastDay {
  double t_days = 0.0;
  double t_unix_s = 0.0;
  double i_deg = 0.0, raan_deg = 0.0;            // the equator chosen by of_date
  double i_j2000_deg = 0.0, raan_j2000_deg = 0.0;
  double pivot_needed_deg = 0.0;      // max |γ| over the day
  double pivot_analytic_deg = 0.0;    // (1 + k) i
  double pivot_rate_needed_deg_s = 0.0;
  double h_min_Nms = 0.0, h_max_Nms = 0.0;
  std::string refusal;  // empty: feasible; else the limit and the numbers
};

struct ForecastResult {
  std::vector<ForecastDay> days;
  double k = 0.0;                      // re/(a − re)
  std::size_t min_index = 0;           // smallest inclination
  long first_refusal = -1;             // index into days, −1 if none
  std::string limit;                   // "pivot travel", "pivot rate", "wheel range"
  double lon_accel_deg_day2 = 0.0;     // triaxiality at the slot (from the epoch state)
  double slot_lon_deg = 0.0;
  double ew_dv_m_s_per_year = 0.0;
  std::string verdict;                 // one line
};

// Throws std::invalid_argument for options out of range.
ForecastResult ComputeForecast(const sim::Scenario& scenario, const ForecastOptions& options);

// CSV with header t_days,utc,i_deg,raan_deg,pivot_needed_deg,... One row a day.
std::string ForecastCsv(const ForecastResult& result, const sim::Scenario& scenario);

}  // namespace tiltops::control
