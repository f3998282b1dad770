// Two-body orbit: classical elements <-> ECI state, Kepler propagation, the RSW orbit frame.
//   Orbit frame (docs/design.md): o1 radial (zenith), o2 along-track, o3 = r × v / |r × v|.
#pragma once

#include <Eigen/Dense>

#include "sim/scenario.hpp"
#include "sim/units.hpp"

namespace tiltops::sim {

struct CartesianState {
  Eigen::Vector3d r_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_m_s = Eigen::Vector3d::Zero();
};

double MeanMotion(double a_m, double mu = kMuEarth_m3_s2);
double TrueToMeanAnomaly(double nu_rad, double e);
double MeanToTrueAnomaly(double M_rad, double e);  // Kepler's equation by Newton's method

// Kepler's equation M = E − e sin E solved for E ∈ (−π, π], with sin E and cos E.
struct EccentricAnomaly {
  double E = 0.0, sin_E = 0.0, cos_E = 1.0;
};
EccentricAnomaly SolveKepler(double M_rad, double e);

CartesianState ElementsToState(const OrbitElements& el, double mu = kMuEarth_m3_s2);
// Angles returned in [0, 2π). Throws std::invalid_argument for a non-elliptic state.
OrbitElements StateToElements(const CartesianState& s, double mu = kMuEarth_m3_s2);
// Exact two-body propagation by dt seconds (advances the mean anomaly).
OrbitElements PropagateElements(const OrbitElements& el, double dt_s, double mu = kMuEarth_m3_s2);

// Two-body propagation of fixed elements (what PropagateElements and ElementsToState give),
// with what does not change in time computed once: the mean motion, the epoch's mean
// anomaly, the perifocal axes in ECI. The state comes from E directly (no ν, no rotation
// matrices per call): the hot path of the reference and the service geometry.
class KeplerOrbit {
 public:
  // Throws std::invalid_argument for a non-elliptic orbit or a bad mu.
  explicit KeplerOrbit(const OrbitElements& el, double mu = kMuEarth_m3_s2);
  OrbitElements ElementsAt(double dt_s) const;  // the elements dt_s after el (ν advanced)
  CartesianState StateAt(double dt_s) const;
  struct Sample {
    OrbitElements elements;
    CartesianState state;
  };
  Sample At(double dt_s) const;  // both, from one solve
  const OrbitElements& elements() const { return el_; }

 private:
  EccentricAnomaly Solve(double dt_s) const;
  CartesianState StateFrom(const EccentricAnomaly& E) const;

  OrbitElements el_;
  double mu_, n_ = 0.0, M0_ = 0.0, beta_ = 0.0, root_ = 1.0;
  Eigen::Vector3d P_, Qv_;  // perifocal x and y axes in ECI
};

// Columns o1, o2, o3 of the orbit (RSW) frame expressed in ECI.
Eigen::Matrix3d OrbitFrame(const CartesianState& s);

// Eq. 8: elapsed time from the ascending node t = (ω + ν)/ω0, with ω + ν wrapped to [0, 2π).
double NodeTimeEq8(const OrbitElements& el, double omega0_rad_s = kEarthRate_rad_s);

}  // namespace tiltops::sim
