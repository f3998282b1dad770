// The orbit over a run, one row a day; see control/orbit_log.hpp.
#include "control/orbit_log.hpp"

#include <algorithm>
#include <cmath>

#include "sim/units.hpp"

namespace tiltops::control {
namespace {

double Round(double v, double scale) { return std::round(v * scale) / scale + 0.0; }

}  // namespace

void OrbitLog::OnFrame(double t_s, const ReferenceModel& reference, double pivot_rad) {
  const long day = static_cast<long>(std::floor(t_s / kDay_s)) + 1;
  if (days_.empty() || day > days_.back().day) {
    OrbitDay d;
    d.day = day;
    d.t_s = t_s;
    const sim::OrbitElements el = reference.ElementsAt(t_s);
    d.i_deg = deg(el.i_rad);
    d.raan_deg = deg(el.raan_rad);
    i_now_deg_ = d.i_deg;
    days_.push_back(d);
  }
  OrbitDay& d = days_.back();
  d.pivot_flown_deg = std::max(d.pivot_flown_deg, std::abs(deg(pivot_rad)));
  while (static_cast<double>(next_sample_) * kSample_s <= t_s) {
    const double ts = static_cast<double>(next_sample_++) * kSample_s;
    if (ts < d.t_s) continue;  // a sample of a day already closed (a late first frame)
    const ReferenceSample r = reference.At(ts);
    const double ideal = r.paper_rate.yaw_rad / reference.omega0() - r.paper.roll_rad;
    d.pivot_needed_deg = std::max(d.pivot_needed_deg, std::abs(deg(ideal)));
    i_now_deg_ = deg(reference.ElementsAt(ts).i_rad);
  }
}

nlohmann::ordered_json OrbitLog::ToJson(const std::string& model) const {
  nlohmann::ordered_json j;
  j["model"] = model;
  j["columns"] = {"day", "t_s", "i_deg", "raan_deg", "pivot_needed_deg", "pivot_flown_deg"};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  double needed_max = 0.0;
  const OrbitDay* lowest = nullptr;
  for (const OrbitDay& d : days_) {
    rows.push_back({d.day, Round(d.t_s, 1e3), Round(d.i_deg, 1e6), Round(d.raan_deg, 1e4),
                    Round(d.pivot_needed_deg, 1e4), Round(d.pivot_flown_deg, 1e4)});
    needed_max = std::max(needed_max, d.pivot_needed_deg);
    if (lowest == nullptr || d.i_deg < lowest->i_deg) lowest = &d;
  }
  if (lowest != nullptr) {
    j["i_start_deg"] = Round(days_.front().i_deg, 1e6);
    j["i_end_deg"] = Round(i_now_deg_, 1e6);
    j["i_min_deg"] = Round(lowest->i_deg, 1e6);
    j["i_min_day"] = lowest->day;
    j["pivot_needed_max_deg"] = Round(needed_max, 1e4);
  }
  j["days"] = std::move(rows);
  return j;
}

}  // namespace tiltops::control
