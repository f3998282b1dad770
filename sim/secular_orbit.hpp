// The orbit a secular run flies (issue 13): two-body motion along an orbit whose plane and
// slot longitude drift by the secular model of sim/secular_drift.
//
// Osculating-mean elements at time t, from elements given in the mean equator and equinox of
// the epoch t0 (OrbitParams::elements):
//   * the orbit normal w(t) (EME2000) integrated by RK4 (12 h, the steps of
//     sim::PropagateOrbitNormal, so the nodes agree with it exactly) under the averaged Sun
//     and Moon quadrupole torques and J2; between nodes a cubic Hermite on the node values
//     and rates (error ~1e-8 deg). The nodes are computed once, on demand, forward and
//     backward from t0: a run of N days costs 2N RK4 steps, not an integration per frame.
//   * i(t), Ω(t) from P(t)·w(t): to the mean equator of date (IAU 2006 precession; nutation
//     and polar motion neglected), the equator the reference attitudes are taken about.
//   * in the plane, the mean longitude l = Ω + ω + M and the longitude of perigee ϖ = Ω + ω
//     (both of date) are what the plane's turning leaves alone: l(t) = l0 + ω⊕ (t − t0) +
//     Δλ(t) − Δλ(t0), ϖ = ϖ0, so ω = ϖ − Ω and M = l − ϖ. As the node moves, the time of the
//     node crossing (Eq. 8) moves with it — a day's geometry is that day's.
//   * Δλ(t): the triaxiality acceleration λ̈ at the slot (sim::CalcTriaxialityLongitudeAccel)
//     with the east–west station keeping it needs, as the ideal cycle of a ±b box: a
//     parabola from the downstream edge to the upstream edge and back, period
//     T = 4 √(b/|λ̈|) (≈ 22 days for b = 0.05° at 116° E), the manoeuvre at the edge
//     reversing the drift. Its phase is tied to t0 = the scenario epoch (the flight-dynamics
//     manoeuvre plan, known to the ground), with the satellite on its slot at t0. The same
//     station keeping removes the drift of an a off synchronous (l advances at ω⊕, the
//     sidereal rate of date, not at the two-body n of the given a).
// a and e stay the epoch's (their secular change at GEO is periodic over days and < 1 km).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "sim/scenario.hpp"
#include "sim/secular_drift.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {

inline constexpr double kSecularNodeStep_s = 43200.0;   // RK4 step, as PropagateOrbitNormal
inline constexpr double kEastWestBoxHalfWidth_rad = 0.05 * kDegToRad;

// Longitude offset (rad) from the slot of the ideal east–west station-keeping cycle, t
// seconds after the cycle's origin (the satellite on its slot, moving upstream).
double EastWestCycleOffset(double t_s, double lon_accel_rad_s2,
                           double box_half_width_rad = kEastWestBoxHalfWidth_rad);

class SecularOrbit {
 public:
  // orbit: elements (mean equator and equinox of the epoch) at orbit.epoch_unix_s. cycle_origin_unix_s: the instant the
  // station-keeping cycle starts on the slot (the scenario epoch). Throws
  // std::invalid_argument for an orbit that is not closed.
  SecularOrbit(const OrbitParams& orbit, double cycle_origin_unix_s, SecularTerms terms = {});

  // Elements of date at UTC Unix time t.
  OrbitElements ElementsAt(double t_unix_s) const;
  // The orbit normal in EME2000 (unit).
  Eigen::Vector3d NormalEme2000At(double t_unix_s) const;
  double epoch_unix_s() const { return t0_; }
  double lon_accel_rad_s2() const { return lon_accel_; }
  double slot_lon_rad() const { return slot_lon_; }
  // Nodes computed so far (for the cost tests).
  std::size_t nodes() const { return forward_.size() + backward_.size(); }

 private:
  struct Node {
    Eigen::Vector3d w, w_dot;
  };
  const Node& NodeAt(long k) const;  // k·step from t0, computed on demand

  OrbitElements epoch_of_date_;
  double a_m_, t0_, cycle_origin_;
  SecularTerms terms_;
  double n_ = 0.0, l0_ = 0.0, varpi_ = 0.0, lon_accel_ = 0.0, slot_lon_ = 0.0, dl0_ = 0.0;
  // Nodes k = 0, 1, 2, ... and k = −1, −2, ... (a pure function of k: the cache changes no
  // number). Not thread-safe: a SecularOrbit belongs to one session's thread.
  mutable std::vector<Node> forward_, backward_;
};

}  // namespace tiltops::sim
