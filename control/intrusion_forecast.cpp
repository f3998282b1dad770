#include "control/intrusion_forecast.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/faults.hpp"

namespace tiltops::control {

std::vector<IntrusionWindow> PredictIntrusionWindows(const sim::Scenario& scenario, sim::FaultBody body, double from_s,
                                                     double to_s, double step_s) {
  if (!(to_s >= from_s) || !std::isfinite(from_s) || !std::isfinite(to_s) || !(step_s > 0.0)) {
    throw std::invalid_argument("intrusion windows: the interval must be finite with to >= from and step > 0");
  }
  sim::Scenario geometry = scenario;
  geometry.faults.clear();  // the geometry only: nothing scheduled
  const sim::FaultModel model(geometry);
  auto weight = [&](double t) { return model.Intrusion(body, t).weight; };
  // The edge between a time without and one with the body in view, to 1 s by bisection.
  auto edge = [&](double out, double in) {
    while (std::abs(in - out) > 1.0) {
      const double mid = 0.5 * (in + out);
      (weight(mid) > 0.0 ? in : out) = mid;
    }
    return in;
  };
  std::vector<IntrusionWindow> windows;
  bool open = false;
  IntrusionWindow w;
  double best = 0.0, t_prev = from_s;
  const long n = static_cast<long>(std::ceil((to_s - from_s) / step_s));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(to_s, from_s + static_cast<double>(k) * step_s);
    const double g = weight(t);
    if (g > 0.0 && !open) {
      open = true;
      w = {k == 0 ? t : edge(t_prev, t), t, t};
      best = g;
    } else if (g > 0.0) {
      if (g > best) {
        best = g;
        w.peak_s = t;
      }
    } else if (open) {
      open = false;
      w.to_s = edge(t, t_prev);
      windows.push_back(w);
    }
    t_prev = t;
  }
  if (open) {
    w.to_s = to_s;
    windows.push_back(w);
  }
  return windows;
}

}  // namespace tiltops::control
