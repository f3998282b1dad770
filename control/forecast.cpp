// The inclined-orbit life forecast; see control/forecast.hpp.
#include "control/forecast.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "control/reference.hpp"
#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/orbit.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

constexpr double kDay = 86400.0;

std::string Fixed(double x, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << x;
  return os.str();
}

// The plan's needs for one day of elements el (the paper's reference, ω0 = Earth rate).
void EvaluateDay(const sim::Scenario& sc, const sim::OrbitElements& el, ForecastDay& d) {
  sim::OrbitParams orbit;
  orbit.elements = el;
  const ReferenceModel model(orbit, kEarthRate_rad_s);
  const auto& sp = sc.spacecraft;
  const auto& pv = sc.control.pivot;
  const double w0 = kEarthRate_rad_s;
  const auto tilt = [&](double t) {
    const auto [ref, rate] = model.PaperAndRateAt(t);
    return rate.yaw_rad / w0 - ref.roll_rad;
  };
  double gmax = 0.0;
  double hmin = sp.h_nominal_Nms, hmax = sp.h_nominal_Nms;
  const double pitch_rate0 = model.PaperAndRateAt(0.0).second.pitch_rad;
  for (double t = 0.0; t <= kSiderealDay_s; t += 600.0) {
    const auto [ref, rate] = model.PaperAndRateAt(t);
    gmax = std::max(gmax, std::abs(rate.yaw_rad / w0 - ref.roll_rad));
    const double h = sp.h_nominal_Nms - sp.Iz * (rate.pitch_rad - pitch_rate0);
    hmin = std::min(hmin, h);
    hmax = std::max(hmax, h);
  }
  double rate_max = 0.0;
  double prev = tilt(pv.first_s + pv.lead_s);
  for (double t = pv.first_s + pv.interval_s; t <= kSiderealDay_s; t += pv.interval_s) {
    const double g = tilt(t + pv.lead_s);
    rate_max = std::max(rate_max, std::abs(g - prev) / (2.0 * pv.tau_s));
    prev = g;
  }
  d.pivot_needed_deg = deg(gmax);
  d.pivot_rate_needed_deg_s = deg(rate_max);
  d.h_min_Nms = hmin;
  d.h_max_Nms = hmax;
  if (gmax > sp.pivot_max_rad) {
    d.refusal = "pivot travel: needs +-" + Fixed(deg(gmax), 3) + " deg, limit +-" +
                Fixed(deg(sp.pivot_max_rad), 3) + " deg";
  } else if (rate_max > sp.pivot_rate_max_rad_s) {
    d.refusal = "pivot rate: needs " + Fixed(deg(rate_max), 4) + " deg/s, limit " +
                Fixed(deg(sp.pivot_rate_max_rad_s), 4) + " deg/s";
  } else if (hmin < sp.h_min_Nms || hmax > sp.h_max_Nms) {
    d.refusal = "wheel range: needs " + Fixed(hmin, 3) + ".." + Fixed(hmax, 3) + " N.m.s, range " +
                Fixed(sp.h_min_Nms, 3) + ".." + Fixed(sp.h_max_Nms, 3);
  }
}

}  // namespace

ForecastResult ComputeForecast(const sim::Scenario& sc, const ForecastOptions& o) {
  if (!(o.years > 0.0 && o.years <= 50.0)) {
    throw std::invalid_argument("forecast: years must be in (0, 50], got " + Fixed(o.years, 3));
  }
  if (!(o.step_days > 0.0 && o.step_days <= 365.0)) {
    throw std::invalid_argument("forecast: step must be in (0, 365] days, got " +
                                Fixed(o.step_days, 3));
  }
  const sim::OrbitElements& el0 = sc.orbit.elements;  // the mean equator and equinox of the epoch
  const double t0 = sc.orbit.epoch_unix_s;
  const double t1 = t0 + o.years * 365.25 * kDay;
  const sim::Ephemeris ephemeris(sc.orbit);
  // The secular model runs in EME2000 (its Sun and Moon are): the epoch's normal taken there.
  const Eigen::Vector3d w0 =
      ephemeris.earth().InertialFromEme2000().transpose() * sim::OrbitNormal(el0.i_rad, el0.raan_rad);
  const std::vector<sim::SecularSample> samples =
      sim::PropagateOrbitNormal(w0, t0, t1, el0.a_m, o.step_days * kDay, o.terms);

  ForecastResult r;
  r.k = kEarthRadius_m / (el0.a_m - kEarthRadius_m);
  // Slot longitude at the epoch: the sub-satellite point, as the ephemeris gives it.
  r.slot_lon_deg = deg(ephemeris.SubSatelliteAt(0.0).lon_rad);
  r.lon_accel_deg_day2 =
      deg(sim::CalcTriaxialityLongitudeAccel(rad(r.slot_lon_deg), el0.a_m)) * kDay * kDay;
  r.ew_dv_m_s_per_year = sim::CalcEastWestDeltaVPerYear(rad(r.slot_lon_deg), el0.a_m);

  r.days.reserve(samples.size());
  for (const sim::SecularSample& s : samples) {
    ForecastDay d;
    d.t_unix_s = s.t_unix_s;
    d.t_days = (s.t_unix_s - t0) / kDay;
    double i = 0.0, raan = 0.0;
    sim::InclinationAndNode(s.w, i, raan);
    d.i_j2000_deg = deg(i);
    d.raan_j2000_deg = deg(raan);
    if (o.of_date) sim::InclinationAndNode(sim::NormalOfDate(s.w, s.t_unix_s), i, raan);
    d.i_deg = deg(i);
    d.raan_deg = deg(raan);
    d.pivot_analytic_deg = (1.0 + r.k) * d.i_deg;
    sim::OrbitElements el = el0;
    el.i_rad = i;
    el.raan_rad = raan;
    EvaluateDay(sc, el, d);
    if (r.first_refusal < 0 && !d.refusal.empty()) {
      r.first_refusal = static_cast<long>(r.days.size());
      r.limit = d.refusal.substr(0, d.refusal.find(':'));
    }
    if (r.days.empty() || d.i_deg < r.days[r.min_index].i_deg) r.min_index = r.days.size();
    r.days.push_back(std::move(d));
  }
  const ForecastDay& lo = r.days[r.min_index];
  const std::string equator = o.of_date ? "equator of date" : "J2000 equator";
  std::ostringstream v;
  if (r.first_refusal >= 0) {
    const ForecastDay& f = r.days[static_cast<std::size_t>(r.first_refusal)];
    v << "plan infeasible from " << sim::FormatIsoUtc(f.t_unix_s).substr(0, 10) << " (day "
      << Fixed(f.t_days, 0) << ", " << Fixed(f.t_days / 365.25, 2) << " y): i = "
      << Fixed(f.i_deg, 3) << " deg (" << equator << "), " << f.refusal
      << "; minimum i " << Fixed(lo.i_deg, 3) << " deg on "
      << sim::FormatIsoUtc(lo.t_unix_s).substr(0, 10);
  } else {
    v << "plan feasible for all " << Fixed(o.years, 1) << " years: largest pivot need "
      << Fixed(std::max_element(r.days.begin(), r.days.end(),
                                [](const ForecastDay& a, const ForecastDay& b) {
                                  return a.pivot_needed_deg < b.pivot_needed_deg;
                                })->pivot_needed_deg, 3)
      << " deg; minimum i " << Fixed(lo.i_deg, 3) << " deg on "
      << sim::FormatIsoUtc(lo.t_unix_s).substr(0, 10);
  }
  r.verdict = v.str();
  return r;
}

std::string ForecastCsv(const ForecastResult& r, const sim::Scenario& sc) {
  std::ostringstream os;
  os << "t_days,utc,i_deg,raan_deg,pivot_needed_deg,pivot_limit_deg,pivot_analytic_deg,"
        "i_j2000_deg,raan_j2000_deg,pivot_rate_needed_deg_s,h_min_Nms,h_max_Nms,feasible\n";
  const std::string limit = Fixed(deg(sc.spacecraft.pivot_max_rad), 3);
  for (const ForecastDay& d : r.days) {
    os << Fixed(d.t_days, 3) << ',' << sim::FormatIsoUtc(d.t_unix_s) << ',' << Fixed(d.i_deg, 6)
       << ',' << Fixed(d.raan_deg, 4) << ',' << Fixed(d.pivot_needed_deg, 6) << ',' << limit << ','
       << Fixed(d.pivot_analytic_deg, 6) << ',' << Fixed(d.i_j2000_deg, 6) << ','
       << Fixed(d.raan_j2000_deg, 4) << ',' << Fixed(d.pivot_rate_needed_deg_s, 6) << ','
       << Fixed(d.h_min_Nms, 5) << ',' << Fixed(d.h_max_Nms, 5) << ','
       << (d.refusal.empty() ? 1 : 0) << '\n';
  }
  return os.str();
}

}  // namespace tiltops::control
