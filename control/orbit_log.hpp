// The orbit over a run, one row a day (issue 13): summary.json "orbit".
//
// Each day of session time (from t = 0, in 86,400-s days) records the ground's inclination and
// node at the day's start (the elements the day's plan works with), the pivot excursion the
// day needed — max |γ*| of the ideal pivot γ* = ψ̇_ref/ω0 − φ_ref (control/pivot_control),
// sampled every 10 min on the ground's reference as the daily plan samples it — and the
// pivot the day flew (max |γ| of the pivot telemetry, every frame). A run of N days keeps N
// rows of a few numbers: a 3-year run, 1,096.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/reference.hpp"

namespace tiltops::control {

struct OrbitDay {
  long day = 0;                  // 1-based
  double t_s = 0.0;              // session time the day started
  double i_deg = 0.0, raan_deg = 0.0;
  double pivot_needed_deg = 0.0; // max |γ*| over the day (reference, every 10 min)
  double pivot_flown_deg = 0.0;  // max |γ| over the day (telemetry, every frame)
};

class OrbitLog {
 public:
  static constexpr double kSample_s = 600.0;
  static constexpr double kDay_s = 86400.0;

  // At every telemetry frame: t (session s), the ground's reference, the pivot telemetry (rad).
  void OnFrame(double t_s, const ReferenceModel& reference, double pivot_rad);
  const std::vector<OrbitDay>& days() const { return days_; }
  // The latest sample's inclination (deg; NaN before the first frame).
  double i_deg() const { return days_.empty() ? std::nan("") : i_now_deg_; }
  // {"model", "days": [[day, t_s, i_deg, raan_deg, pivot_needed_deg, pivot_flown_deg], ...],
  //  "columns", "i_start_deg", "i_end_deg", "i_min_deg", "i_min_day", "pivot_needed_max_deg"}
  nlohmann::ordered_json ToJson(const std::string& model) const;

 private:
  std::vector<OrbitDay> days_;
  long next_sample_ = 0;  // index of the next 10-min sample
  double i_now_deg_ = 0.0;
};

}  // namespace tiltops::control
