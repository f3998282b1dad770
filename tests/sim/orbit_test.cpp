// Facts about sim/orbit.cpp: element/state conversions invert each other, Kepler's
// equation is solved (on both sides of the small-e series branch), KeplerOrbit is the
// element-by-element propagation, two-body propagation is periodic, conserves energy and angular
// momentum, agrees with an independent numerical integration of r'' = −μ r/|r|³, and
// Eq. 8 gives the time since the ascending node.
#include "sim/orbit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace tiltops::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

double AngleDiff(double a, double b) {  // a − b wrapped to (−π, π]
  double d = std::fmod(a - b, kTwoPi);
  if (d <= -kPi) d += kTwoPi;
  if (d > kPi) d -= kTwoPi;
  return d;
}

// The paper's example (Sec. II).
OrbitElements PaperElements() {
  return OrbitElements{42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
}

std::vector<OrbitElements> ElementSets() {
  return {
      PaperElements(),
      {42164.17e3, 0.0003, rad(0.05), rad(80.0), rad(300.0), rad(170.0)},   // near-GEO, tiny i
      {7000e3, 0.01, rad(51.6), rad(10.0), rad(45.0), rad(359.0)},          // LEO
      {26600e3, 0.72, rad(63.4), rad(300.0), rad(270.0), rad(180.0)},       // Molniya, apogee
      {15000e3, 0.3, rad(150.0), rad(200.0), rad(10.0), rad(95.0)},         // retrograde
  };
}

double Energy(const CartesianState& s) {
  return 0.5 * s.v_m_s.squaredNorm() - kMuEarth_m3_s2 / s.r_m.norm();
}

TEST(OrbitTest, ElementsStateElementsRoundTrip) {
  for (const OrbitElements& el : ElementSets()) {
    SCOPED_TRACE(::testing::Message() << "a=" << el.a_m << " e=" << el.e << " i=" << deg(el.i_rad));
    const CartesianState s = ElementsToState(el);
    // Vis-viva and |h| = √(μ p) hold for the generated state.
    EXPECT_NEAR(s.v_m_s.squaredNorm(), kMuEarth_m3_s2 * (2.0 / s.r_m.norm() - 1.0 / el.a_m),
                1e-9 * s.v_m_s.squaredNorm());
    EXPECT_NEAR(s.r_m.cross(s.v_m_s).norm(),
                std::sqrt(kMuEarth_m3_s2 * el.a_m * (1.0 - el.e * el.e)), 1e-3);
    const OrbitElements back = StateToElements(s);
    EXPECT_NEAR(back.a_m, el.a_m, 1e-6);
    EXPECT_NEAR(back.e, el.e, 1e-12);
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-9);
    EXPECT_NEAR(AngleDiff(back.raan_rad, el.raan_rad), 0.0, 1e-9);
    EXPECT_NEAR(AngleDiff(back.argp_rad, el.argp_rad), 0.0, 1e-9);
    EXPECT_NEAR(AngleDiff(back.nu_rad, el.nu_rad), 0.0, 1e-9);
    for (double ang : {back.raan_rad, back.argp_rad, back.nu_rad}) {
      EXPECT_GE(ang, 0.0);
      EXPECT_LT(ang, kTwoPi);
    }
    const CartesianState s2 = ElementsToState(back);
    EXPECT_EIGEN_NEAR(s2.r_m, s.r_m, 1e-6);
    EXPECT_EIGEN_NEAR(s2.v_m_s, s.v_m_s, 1e-9);
  }
}

TEST(OrbitTest, CircularAndEquatorialStatesRoundTripThroughTheState) {
  // ω (and for i = 0 also Ω) are undefined; the state, i and ω + ν (+ Ω) must survive.
  for (const OrbitElements& el :
       {OrbitElements{42164e3, 0.0, rad(2.0), rad(100.0), 0.0, rad(30.0)},
        OrbitElements{42164e3, 0.0, 0.0, 0.0, 0.0, rad(250.0)},
        OrbitElements{42164e3, 0.001, 0.0, 0.0, rad(40.0), rad(10.0)}}) {
    const CartesianState s = ElementsToState(el);
    const OrbitElements back = StateToElements(s);
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-12);
    EXPECT_NEAR(AngleDiff(back.raan_rad + back.argp_rad + back.nu_rad,
                          el.raan_rad + el.argp_rad + el.nu_rad), 0.0, 1e-12);
    const CartesianState s2 = ElementsToState(back);
    EXPECT_EIGEN_NEAR(s2.r_m, s.r_m, 1e-6);
    EXPECT_EIGEN_NEAR(s2.v_m_s, s.v_m_s, 1e-9);
  }
}

TEST(OrbitTest, StateToElementsRejectsNonEllipticAndDegenerateStates) {
  const double r = 42164e3;
  const double v_esc = std::sqrt(2.0 * kMuEarth_m3_s2 / r);
  // Parabolic and hyperbolic.
  EXPECT_THROW(StateToElements({Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(0, v_esc, 0)}),
               std::invalid_argument);
  EXPECT_THROW(StateToElements({Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(0, 1.5 * v_esc, 0)}),
               std::invalid_argument);
  // Radial velocity only: no orbit plane. Zero position.
  EXPECT_THROW(StateToElements({Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(100.0, 0, 0)}),
               std::invalid_argument);
  EXPECT_THROW(StateToElements({Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 3000.0, 0)}),
               std::invalid_argument);
  OrbitElements bad = PaperElements();
  bad.e = 1.0;
  EXPECT_THROW(ElementsToState(bad), std::invalid_argument);
  try {
    StateToElements({Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(0, 1.5 * v_esc, 0)});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("StateToElements"), std::string::npos) << e.what();
  }
}

TEST(OrbitTest, MeanToTrueAnomalySolvesKeplersEquation) {
  // Vallado, Fundamentals of Astrodynamics, Example 2-1: M = 235.4°, e = 0.4 → E = 220.512074767522°.
  {
    const double nu = MeanToTrueAnomaly(rad(235.4), 0.4);
    const double E = std::atan2(std::sqrt(1.0 - 0.16) * std::sin(nu), 0.4 + std::cos(nu));
    EXPECT_NEAR(AngleDiff(E, rad(220.512074767522)), 0.0, 1e-11);
  }
  for (double e : {0.0, 7e-5, 0.1, 0.5, 0.9, 0.99, 0.999}) {
    for (int k = -36; k <= 72; ++k) {
      const double M = rad(5.0 * k + 0.3);
      const double nu = MeanToTrueAnomaly(M, e);
      ASSERT_GE(nu, 0.0);
      ASSERT_LT(nu, kTwoPi);
      // Independent: eccentric anomaly from ν by the half-angle formula, then Kepler.
      const double E = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(0.5 * nu));
      EXPECT_NEAR(AngleDiff(E - e * std::sin(E), M), 0.0, 1e-12) << "e=" << e << " M=" << M;
      EXPECT_NEAR(AngleDiff(TrueToMeanAnomaly(nu, e), M), 0.0, 1e-12) << "e=" << e;
    }
  }
  // Circular orbit: all anomalies coincide.
  EXPECT_NEAR(MeanToTrueAnomaly(1.234, 0.0), 1.234, 1e-15);
  EXPECT_THROW(MeanToTrueAnomaly(1.0, 1.0), std::invalid_argument);
}

TEST(OrbitTest, SolveKeplerIsAccurateOnBothSidesOfTheSeriesBranch) {
  // Below e = 0.05 E comes from one sincos of M and series in δ = E − M; above, from Newton
  // on E. Either way: Kepler's equation to rounding, sin E and cos E consistent with E, and
  // no step in E where the branch changes.
  for (double e : {0.0, 1e-9, 7e-5, 2e-3, 0.0499999, 0.05, 0.05000001, 0.3, 0.95}) {
    for (int k = -720; k <= 720; ++k) {
      const double M = rad(0.25 * k + 0.01);
      const EccentricAnomaly a = SolveKepler(M, e);
      ASSERT_GT(a.E, -kPi - 1e-12);
      ASSERT_LE(a.E, kPi + 1e-12);
      // Rounding of E − e sin E itself: a few ulp of |M|.
      const double tol = 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(M));
      EXPECT_NEAR(AngleDiff(a.E - e * std::sin(a.E), M), 0.0, tol) << "e=" << e << " M=" << M;
      EXPECT_NEAR(a.sin_E, std::sin(a.E), 1e-15);
      EXPECT_NEAR(a.cos_E, std::cos(a.E), 1e-15);
    }
  }
  for (double M : {-3.0, -1.0, 0.5, 2.0, 3.1}) {
    EXPECT_NEAR(SolveKepler(M, std::nextafter(0.05, 0.0)).E, SolveKepler(M, 0.05).E, 1e-14);
  }
  EXPECT_THROW(SolveKepler(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SolveKepler(std::nan(""), 0.1), std::invalid_argument);
}

TEST(OrbitTest, KeplerOrbitIsPropagateElementsAndElementsToState) {
  // The precomputed propagator (the per-frame path) against the element-by-element one.
  for (const OrbitElements& el : ElementSets()) {
    const KeplerOrbit orbit(el);
    for (double dt : {0.0, 1.0, 3600.0, 43082.0, 86164.1, 1e6, 3.1e7, -5000.0}) {
      const OrbitElements ref = PropagateElements(el, dt);
      const CartesianState s_ref = ElementsToState(ref);
      const KeplerOrbit::Sample got = orbit.At(dt);
      EXPECT_NEAR(AngleDiff(got.elements.nu_rad, ref.nu_rad), 0.0, 1e-13) << "dt=" << dt;
      EXPECT_NEAR(AngleDiff(orbit.ElementsAt(dt).nu_rad, ref.nu_rad), 0.0, 1e-13);
      EXPECT_EQ(got.elements.a_m, el.a_m);
      EXPECT_EQ(got.elements.raan_rad, el.raan_rad);
      const double r = s_ref.r_m.norm(), v = s_ref.v_m_s.norm();
      EXPECT_LT((got.state.r_m - s_ref.r_m).norm(), 1e-13 * r) << "dt=" << dt << " e=" << el.e;
      EXPECT_LT((got.state.v_m_s - s_ref.v_m_s).norm(), 1e-13 * v) << "dt=" << dt << " e=" << el.e;
      EXPECT_LT((orbit.StateAt(dt).r_m - got.state.r_m).norm(), 1e-9);
    }
  }
  EXPECT_THROW(KeplerOrbit(OrbitElements{42164e3, 1.2, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(KeplerOrbit(PaperElements()).StateAt(std::nan("")), std::invalid_argument);
}

TEST(OrbitTest, PropagationOverOnePeriodReturnsToTheStart) {
  for (const OrbitElements& el : ElementSets()) {
    const double period = kTwoPi / MeanMotion(el.a_m);
    const CartesianState s0 = ElementsToState(el);
    for (int orbits : {1, 3}) {
      const CartesianState s1 = ElementsToState(PropagateElements(el, orbits * period));
      EXPECT_EIGEN_NEAR(s1.r_m, s0.r_m, 1e-3);
    }
    // Half a period moves the satellite (a sanity check that propagation does something).
    EXPECT_GT((ElementsToState(PropagateElements(el, 0.5 * period)).r_m - s0.r_m).norm(),
              el.a_m);
  }
  // The GEO period of a = 42,166.9 km is within seconds of the sidereal day.
  EXPECT_NEAR(kTwoPi / MeanMotion(42166.9e3), kSiderealDay_s, 10.0);
}

TEST(OrbitTest, PropagationConservesEnergyAndAngularMomentum) {
  for (const OrbitElements& el : ElementSets()) {
    const CartesianState s0 = ElementsToState(el);
    const double E0 = Energy(s0);
    const Eigen::Vector3d h0 = s0.r_m.cross(s0.v_m_s);
    for (double t = -86400.0; t <= 3.0 * 86400.0; t += 3571.0) {
      const CartesianState s = ElementsToState(PropagateElements(el, t));
      EXPECT_NEAR(Energy(s), E0, 1e-11 * std::abs(E0));
      EXPECT_EIGEN_NEAR(s.r_m.cross(s.v_m_s), h0, 1e-11 * h0.norm());
    }
  }
}

// Independent check: fixed-step RK4 on r'' = −μ r/|r|³.
CartesianState IntegrateRk4(CartesianState s, double duration_s, double h) {
  using V6 = Eigen::Matrix<double, 6, 1>;
  auto f = [](const V6& y) {
    V6 d;
    const Eigen::Vector3d r = y.head<3>();
    const double rn = r.norm();
    d.head<3>() = y.tail<3>();
    d.tail<3>() = -kMuEarth_m3_s2 / (rn * rn * rn) * r;
    return d;
  };
  V6 y;
  y << s.r_m, s.v_m_s;
  const int steps = static_cast<int>(std::lround(duration_s / h));
  for (int k = 0; k < steps; ++k) {
    const V6 k1 = f(y);
    const V6 k2 = f(y + 0.5 * h * k1);
    const V6 k3 = f(y + 0.5 * h * k2);
    const V6 k4 = f(y + h * k3);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return CartesianState{y.head<3>(), y.tail<3>()};
}

TEST(OrbitTest, KeplerPropagationAgreesWithNumericalIntegration) {
  for (const OrbitElements& el :
       {PaperElements(), OrbitElements{20000e3, 0.2, rad(30.0), rad(40.0), rad(50.0), rad(60.0)}}) {
    const double duration = 86400.0;
    const CartesianState numeric = IntegrateRk4(ElementsToState(el), duration, 10.0);
    const CartesianState kepler = ElementsToState(PropagateElements(el, duration));
    EXPECT_EIGEN_NEAR(numeric.r_m, kepler.r_m, 10.0);
    EXPECT_EIGEN_NEAR(numeric.v_m_s, kepler.v_m_s, 1e-3);
  }
}

TEST(OrbitTest, OrbitFrameIsRswOfTheActualOrbit) {
  const CartesianState s = ElementsToState(PaperElements());
  const Eigen::Matrix3d O = OrbitFrame(s);
  EXPECT_EIGEN_NEAR(O.transpose() * O, Eigen::Matrix3d::Identity(), 1e-14);
  EXPECT_NEAR(O.determinant(), 1.0, 1e-14);
  EXPECT_EIGEN_NEAR(O.col(0), s.r_m.normalized(), 1e-15);           // o1 zenith
  EXPECT_NEAR(O.col(2).dot(s.v_m_s), 0.0, 1e-9);                    // v in the o1–o2 plane
  EXPECT_GT(O.col(1).dot(s.v_m_s), 0.999 * s.v_m_s.norm());         // o2 along-track
  // o3 is the orbit normal, tilted from the Earth's pole by the inclination.
  EXPECT_NEAR(std::acos(O(2, 2)), rad(2.0), 1e-12);
}

TEST(OrbitTest, Eq8TimeSinceNodeForThePapersExample) {
  const OrbitElements el = PaperElements();
  const double t_node = NodeTimeEq8(el);
  EXPECT_NEAR(t_node, (el.argp_rad + el.nu_rad) / kEarthRate_rad_s, 1e-9);
  // (23.05° + 20.094°)/ω0 = 10,326.29 s = 0.1195 (solar) day. The paper prints 0.622 day
  // (53,757 s); that is (23.05° + 200.94°)·86400 s/360°, i.e. ν typed as 20.094 for 200.94
  // and ω0 = 2π/86400 s; it does not follow from these elements.
  EXPECT_NEAR(t_node, 10326.29, 0.01);
  EXPECT_NEAR(t_node / 86400.0, 0.1195, 1e-4);

  // Eq. 8 is the time since the node of a near-circular orbit: going back t_node puts
  // the satellite within the eccentricity (2e) and ω0 ≠ n errors of the node (z ≈ 0).
  const OrbitElements at_node = PropagateElements(el, -t_node);
  const double u = AngleDiff(at_node.argp_rad + at_node.nu_rad, 0.0);
  const double rate_error = std::abs(1.0 - MeanMotion(el.a_m) / kEarthRate_rad_s) * kTwoPi;
  EXPECT_LT(std::abs(u), 2.0 * el.e + rate_error + 1e-9);
  EXPECT_LT(std::abs(ElementsToState(at_node).r_m.z()), 10e3);  // < 10 km of 42,000 km

  // ω + ν ≥ 2π wraps.
  OrbitElements wrapped = el;
  wrapped.argp_rad = rad(300.0);
  wrapped.nu_rad = rad(100.0);
  EXPECT_NEAR(NodeTimeEq8(wrapped), rad(40.0) / kEarthRate_rad_s, 1e-6);
}

}  // namespace
}  // namespace tiltops::sim
