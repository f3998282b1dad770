// Reference attitudes of an inclined geostationary orbit (paper Sec. II).
//   Eq. 1  sin δlat = sin i sin ω0t           Eq. 3  δlat = i sin ω0t
//   Eq. 2  cos i = tan(ω0t + δlon) cot ω0t    Eq. 4  δlon = −(i²/4) sin 2ω0t
//   Eq. 5  Δφ = asin[re sin δlat / √(re² + a² − 2 a re cos δlat)]
//   Eq. 6  Δθ = asin[re sin δlon / √(re² + a² − 2 a re cos δlon)]
//   Eq. 7  Δψ = i cos ω0t
//   Eq. 8  t = (ω + ν)/ω0 (time since the ascending node)
//   φ_ref = −Δφ, θ_ref = −Δθ, ψ_ref = −Δψ.
// Plus the exact geometric reference: −x at the fixed ground target, z in the plane of the
// boresight and the Earth's axis (polarization fixed), as 3-2-1 angles from the orbit frame.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "sim/attitude321.hpp"
#include "sim/orbit.hpp"
#include "sim/scenario.hpp"
#include "sim/secular_orbit.hpp"

namespace tiltops::control {

// The 3-2-1 attitude angles and their direction-cosine matrices (sim/attitude321.hpp).
using sim::Attitude321;
using sim::DcmFromEuler;
using sim::EulerFromDcm;

// The small-angle and exact building blocks, as free functions of ω0t (the argument of
// latitude measured from the ascending node) so that tests can compare them directly.
double DeltaLatExact(double i_rad, double u_rad);   // Eq. 1
double DeltaLonExact(double i_rad, double u_rad);   // Eq. 2, continuous in u
double DeltaLatSmall(double i_rad, double u_rad);   // Eq. 3
double DeltaLonSmall(double i_rad, double u_rad);   // Eq. 4
double DeltaRollEq5(double dlat_rad, double a_m, double re_m = kEarthRadius_m);
double DeltaPitchEq6(double dlon_rad, double a_m, double re_m = kEarthRadius_m);
double DeltaYawEq7(double i_rad, double u_rad);


struct ReferenceSample {
  double t_s = 0.0;        // since the scenario epoch
  double t_node_s = 0.0;   // Eq. 8 on the propagated osculating elements
  double u_rad = 0.0;      // ω0 · t_node
  double dlat_rad = 0.0, dlon_rad = 0.0;  // Eqs. 1–2
  Attitude321 paper;       // −Eqs. 5, 6 (with Eqs. 1–2) and −Eq. 7: what the control uses
  Attitude321 small;       // −Eqs. 5, 6 with the small-angle Eqs. 3–4, and −Eq. 7
  Attitude321 geometric;   // exact geometric reference
  // Time derivative of `paper` (for θ̇_ref of Eq. 20), by central difference.
  Attitude321 paper_rate;
};

class TargetReference;

class ReferenceModel {
 public:
  ReferenceModel(const sim::OrbitParams& orbit, double omega0_rad_s = kEarthRate_rad_s);
  // Issue 14: with a target, PaperAt/PaperAndRateAt (what the controllers track) give the
  // exact geometric reference toward it (control/target_reference.hpp) instead of Eqs. 5–7.
  void FollowTarget(std::shared_ptr<const TargetReference> target) { target_ = std::move(target); }
  bool follows_target() const { return target_ != nullptr; }
  const std::shared_ptr<const TargetReference>& target() const { return target_; }
  // Issue 13: the elements drift by the secular model (sim/secular_orbit.hpp) instead of the
  // two-body propagation of the elements; t_s = 0 is orbit.epoch_unix_s.
  void PropagateSecular(std::shared_ptr<const sim::SecularOrbit> secular);
  const sim::SecularOrbit* secular() const { return secular_.get(); }

  ReferenceSample At(double t_s) const;
  // Only the paper's reference (what the control tracks) and t_node: one Kepler solve,
  // for the per-frame hot path.
  Attitude321 PaperAt(double t_s, double* t_node_s = nullptr) const;
  // The paper's reference and its rate (central difference as in At), without the
  // geometric and small-angle variants: what the controllers need.
  std::pair<Attitude321, Attitude321> PaperAndRateAt(double t_s) const;
  // The instants PaperAndRateAt(t_s) asks PaperAt for: t_s and t_s ± the half step.
  static std::array<double, 3> RateInstants(double t_s);
  double TimeSinceNode(double t_s) const;       // seconds since the last ascending node
  double NextAscendingNode(double t_s) const;   // scenario time of the next node after t_s
  double NextDescendingNode(double t_s) const;
  sim::CartesianState StateAt(double t_s) const;
  sim::OrbitElements ElementsAt(double t_s) const;
  double omega0() const { return omega0_; }
  // A PaperAt(t_s) computed elsewhere (the session's lookahead, on an equal copy of this
  // model): remembered as if solved here, for the controllers' later asks at t_s.
  void Remember(double t_s, double t_node_s, const Attitude321& paper) const;
  // Kepler solves done by PaperAt (the rest were remembered): for tests and benchmarks.
  long paper_solves() const { return solves_; }

 private:
  struct CacheEntry {
    double t_s = std::numeric_limits<double>::quiet_NaN();
    double t_node_s = 0.0;
    Attitude321 paper;
  };

  sim::OrbitParams orbit_;
  std::optional<sim::KeplerOrbit> kepler_;  // set once the orbit is checked
  double omega0_;
  std::shared_ptr<const TargetReference> target_;  // issue 14
  std::shared_ptr<const sim::SecularOrbit> secular_;  // issue 13
  // The last instants PaperAt solved (a pure function of t: the cache changes no number).
  // Not thread-safe: a ReferenceModel belongs to one session's thread.
  mutable std::array<CacheEntry, 8> cache_{};
  mutable size_t cache_next_ = 0;
  mutable long solves_ = 0;
};

}  // namespace tiltops::control
