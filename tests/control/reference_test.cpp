// Facts about control/reference.cpp (paper Sec. II): the small-angle Eqs. 3–4 differ
// from the exact Eqs. 1–2 by the first neglected series terms; Eq. 5 is the exact
// off-nadir angle of a target on the satellite's meridian; pitch varies at twice the
// orbital frequency; and the paper's references (−Eqs. 5, 6, 7) agree in sign and size
// with the exact geometric reference (−x at the ground target, z toward the pole), which
// pins the sign conventions of docs/design.md. Node-time helpers land on the nodes.
#include "control/reference.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace tiltops::control {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
const double kI = rad(2.0);

sim::OrbitParams PaperOrbit() {
  sim::OrbitParams p;
  p.epoch_utc = "2000-03-21T00:00:00Z";
  p.elements = sim::OrbitElements{42166.9e3, 0.00007, kI, rad(235.28), rad(23.05), rad(20.094)};
  return p;
}

sim::OrbitParams CircularOrbit(double u0_rad) {
  sim::OrbitParams p;
  p.elements = sim::OrbitElements{42166.9e3, 0.0, kI, rad(235.28), 0.0, u0_rad};
  return p;
}

// re/(a − re): the off-nadir angle per unit of ground-arc angle seen from GEO.
double NadirGain(double a_m) { return kEarthRadius_m / (a_m - kEarthRadius_m); }

double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

TEST(ReferenceTest, EulerDcmRoundTripAndSmallAngleAxes) {
  for (const Attitude321& a : {Attitude321{0.3, -1.2, 2.5}, Attitude321{-0.7, 3.0, -0.2},
                               Attitude321{1.4, 0.1, -3.0}, Attitude321{0.0, 0.0, 0.0}}) {
    const Eigen::Matrix3d C = DcmFromEuler(a);
    EXPECT_EIGEN_NEAR(C * C.transpose(), Eigen::Matrix3d::Identity(), 1e-15);
    EXPECT_NEAR(C.determinant(), 1.0, 1e-15);
    const Attitude321 b = EulerFromDcm(C);
    EXPECT_NEAR(b.roll_rad, a.roll_rad, 1e-12);
    EXPECT_NEAR(b.pitch_rad, a.pitch_rad, 1e-12);
    EXPECT_NEAR(b.yaw_rad, a.yaw_rad, 1e-12);
  }
  // Small angles: rows of C_bo are body axes in orbit components.
  const double phi = 1e-4, theta = 2e-4, psi = -3e-4;
  const Eigen::Matrix3d C = DcmFromEuler({phi, theta, psi});
  EXPECT_EIGEN_NEAR(C.row(0).transpose(), Eigen::Vector3d(1.0, theta, -phi), 1e-7);  // x
  EXPECT_EIGEN_NEAR(C.row(2).transpose(), Eigen::Vector3d(phi, -psi, 1.0), 1e-7);    // z
  // A pure pitch θ about z (orbit normal) tips x toward +o2 (along-track).
  EXPECT_GT(DcmFromEuler({0.0, 0.1, 0.0})(0, 1), 0.0);
}

TEST(ReferenceTest, DcmFromEulerIsTheProductOfTheThreeFrameRotations) {
  // The multiplied-out DCM against R1(ψ) R2(φ) R3(θ) as three matrices: equal to the bit,
  // over the whole circle and at the exact angles (0, ±π/2) where terms vanish.
  auto product = [](const Attitude321& a) {
    const double ct = std::cos(a.pitch_rad), st = std::sin(a.pitch_rad);
    const double cp = std::cos(a.roll_rad), sp = std::sin(a.roll_rad);
    const double cy = std::cos(a.yaw_rad), sy = std::sin(a.yaw_rad);
    Eigen::Matrix3d R3, R2, R1;
    R3 << ct, st, 0.0, -st, ct, 0.0, 0.0, 0.0, 1.0;
    R2 << cp, 0.0, -sp, 0.0, 1.0, 0.0, sp, 0.0, cp;
    R1 << 1.0, 0.0, 0.0, 0.0, cy, sy, 0.0, -sy, cy;
    return Eigen::Matrix3d(R1 * R2 * R3);
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi), small(-0.05, 0.05);
  std::vector<Attitude321> cases;
  for (int k = 0; k < 2000; ++k) cases.push_back({angle(rng), angle(rng), angle(rng)});
  for (int k = 0; k < 2000; ++k) cases.push_back({small(rng), small(rng), small(rng)});
  for (double r : {0.0, -0.0, kPi / 2, -kPi / 2, 1e-3}) {
    for (double p : {0.0, -0.0, kPi / 2, 2e-3}) {
      for (double y : {0.0, -0.0, -kPi / 2, 3e-3}) cases.push_back({r, p, y});
    }
  }
  for (const Attitude321& a : cases) {
    const Eigen::Matrix3d C = DcmFromEuler(a), P = product(a);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        ASSERT_EQ(C(i, j), P(i, j)) << "(" << i << "," << j << ") at roll " << a.roll_rad << " pitch "
                                    << a.pitch_rad << " yaw " << a.yaw_rad;
      }
    }
  }
}

TEST(ReferenceTest, SmallAngleLatitudeErrorIsTheCubicTerm) {
  // asin(sin i sin u) − i sin u = −(i³/6) sin u cos²u + O(i⁵); max |sin u cos²u| = 2/(3√3).
  const double bound = std::pow(kI, 3) / 6.0 * 2.0 / (3.0 * std::sqrt(3.0));
  double worst = 0.0;
  for (int k = 0; k < 720; ++k) {
    const double u = rad(0.5 * k);
    const double err = DeltaLatExact(kI, u) - DeltaLatSmall(kI, u);
    EXPECT_NEAR(err, -std::pow(kI, 3) / 6.0 * std::sin(u) * std::pow(std::cos(u), 2),
                std::pow(kI, 5));
    worst = std::max(worst, std::abs(err));
  }
  EXPECT_LT(worst, bound + std::pow(kI, 5));
  EXPECT_GT(worst, 0.9 * bound);  // the approximation error really is this large
  // Exact value at the top of the orbit: the latitude equals the inclination.
  EXPECT_NEAR(DeltaLatExact(rad(60.0), kPi / 2), rad(60.0), 1e-15);
}

TEST(ReferenceTest, SmallAngleLongitudeErrorIsTheQuarticTerm) {
  // tan(u + δ) = cos i tan u  ⇒  δ = −k sin 2u + (k²/2) sin 4u − …, k = tan²(i/2)
  //   = −(i²/4) sin 2u − (i⁴/24) sin 2u + (i⁴/32) sin 4u + O(i⁶).
  const double i4 = std::pow(kI, 4);
  for (int k = 0; k < 720; ++k) {
    const double u = rad(0.5 * k);
    const double exact = DeltaLonExact(kI, u);
    const double err = exact - DeltaLonSmall(kI, u);
    EXPECT_NEAR(err, -i4 / 24.0 * std::sin(2 * u) + i4 / 32.0 * std::sin(4 * u),
                std::pow(kI, 6));
    EXPECT_LT(std::abs(err), i4 * (1.0 / 24.0 + 1.0 / 32.0));
    // Eq. 2 as printed: cos i = tan(u + δlon) cot u (away from where tan/cot blow up).
    if (std::abs(std::sin(2 * u)) > 0.1) {
      EXPECT_NEAR(std::tan(u + exact) / std::tan(u), std::cos(kI), 1e-12) << "u=" << deg(u);
    }
  }
  // Continuous through u = ±90°, where tan u flips sign.
  for (double u : {kPi / 2, 3 * kPi / 2}) {
    EXPECT_NEAR(DeltaLonExact(kI, u - 1e-7), DeltaLonExact(kI, u + 1e-7), 1e-9);
  }
  // A steep orbit: at u = 45°, tan(45° + δ) = cos 60° ⇒ δ = atan(0.5) − 45°.
  EXPECT_NEAR(DeltaLonExact(rad(60.0), kPi / 4), std::atan(0.5) - kPi / 4, 1e-15);
}

TEST(ReferenceTest, Eq5IsTheOffNadirAngleOfTheTargetAndScalesAsReOverAMinusRe) {
  const double a = 42166.9e3;
  // Satellite at latitude δ above a target on the equator on the same meridian.
  for (double d_deg : {0.5, 1.0, 2.0, 5.0}) {
    const double d = rad(d_deg);
    const Eigen::Vector3d sat = a * Eigen::Vector3d(std::cos(d), 0.0, std::sin(d));
    const Eigen::Vector3d target(kEarthRadius_m, 0.0, 0.0);
    const double off_nadir = std::acos((-sat.normalized()).dot((target - sat).normalized()));
    EXPECT_NEAR(DeltaRollEq5(d, a), off_nadir, 1e-12) << d_deg;
  }
  // Amplitude at i = 2°: (re/(a − re))·i = 0.3565°, to second order in i.
  const double amp = DeltaRollEq5(DeltaLatExact(kI, kPi / 2), a);
  EXPECT_NEAR(amp, NadirGain(a) * kI, 1e-3 * NadirGain(a) * kI);
  EXPECT_NEAR(deg(amp), 0.3565, 1e-3);
  // Pitch (Eq. 6 on Eq. 4): amplitude (re/(a − re))·i²/4 = 0.0031°.
  EXPECT_NEAR(deg(DeltaPitchEq6(DeltaLonSmall(kI, kPi / 4), a)), -0.00311, 2e-5);
}

TEST(ReferenceTest, SmallAngleReferencesAgreeWithExactOnes) {
  const ReferenceModel model(PaperOrbit());
  const double g = NadirGain(PaperOrbit().elements.a_m);
  const double lat_bound = std::pow(kI, 3) / 6.0 * 2.0 / (3.0 * std::sqrt(3.0));
  const double lon_bound = std::pow(kI, 4) * (1.0 / 24.0 + 1.0 / 32.0);
  for (double t = 0.0; t <= 86400.0; t += 600.0) {
    const ReferenceSample s = model.At(t);
    EXPECT_LT(std::abs(s.small.roll_rad - s.paper.roll_rad), 1.01 * g * lat_bound) << t;
    EXPECT_LT(std::abs(s.small.pitch_rad - s.paper.pitch_rad), 1.01 * g * lon_bound) << t;
    EXPECT_EQ(s.small.yaw_rad, s.paper.yaw_rad);
  }
}

// Sign changes of roll, pitch and yaw over one revolution (u advances by 2π).
TEST(ReferenceTest, PitchHasTwiceTheFrequencyOfRollAndYaw) {
  const ReferenceModel model(PaperOrbit());
  const double period = kTwoPi / sim::MeanMotion(PaperOrbit().elements.a_m);
  int roll_changes = 0, pitch_changes = 0, yaw_changes = 0;
  ReferenceSample prev = model.At(0.0);
  for (double t = 600.0; t < period; t += 600.0) {
    const ReferenceSample s = model.At(t);
    roll_changes += Sign(s.paper.roll_rad) != Sign(prev.paper.roll_rad);
    pitch_changes += Sign(s.paper.pitch_rad) != Sign(prev.paper.pitch_rad);
    yaw_changes += Sign(s.paper.yaw_rad) != Sign(prev.paper.yaw_rad);
    prev = s;
  }
  EXPECT_EQ(roll_changes, 2);
  EXPECT_EQ(yaw_changes, 2);
  EXPECT_EQ(pitch_changes, 4);
}

// The geometry that pins every sign, on a circular orbit.
TEST(ReferenceTest, GeometricReferenceAtMaxNorthLatitudeAndAtTheNode) {
  const double g = NadirGain(42166.9e3);
  {
    // u = 90°: satellite at +i latitude, the target is south of nadir. The boresight −x
    // must tilt toward −o3 (south): x gets a +o3 component, i.e. roll φ < 0 = −Δφ.
    const ReferenceModel model(CircularOrbit(kPi / 2));
    const ReferenceSample s = model.At(0.0);
    EXPECT_NEAR(s.u_rad, kPi / 2, 1e-12);
    EXPECT_LT(s.geometric.roll_rad, 0.0);
    EXPECT_NEAR(s.geometric.roll_rad, s.paper.roll_rad, 1e-9);
    EXPECT_NEAR(s.geometric.roll_rad, -g * kI, 1e-3 * g * kI);
    EXPECT_NEAR(s.geometric.yaw_rad, 0.0, 1e-9);     // o3 is the local north here
    EXPECT_NEAR(s.geometric.pitch_rad, 0.0, 1e-9);
  }
  {
    // u = 0 (ascending node): the target is at nadir; o3 leans west of north by i, so
    // the pitch axis z (toward the pole) has an o2 component +sin i: yaw ψ = −i = −Δψ.
    const ReferenceModel model(CircularOrbit(0.0));
    const ReferenceSample s = model.At(0.0);
    EXPECT_NEAR(s.geometric.yaw_rad, -kI, 1e-12);
    EXPECT_NEAR(s.paper.yaw_rad, -kI, 1e-15);
    EXPECT_NEAR(s.geometric.roll_rad, 0.0, 1e-12);
    EXPECT_NEAR(s.geometric.pitch_rad, 0.0, 1e-12);
  }
  {
    // u = 45°: the satellite lags the station in longitude (δlon < 0), yet the target is
    // BEHIND it along the tilted track (the north–south offset projects onto o2 by
    // −δlat·i cos u = 2·δlon), so −x tilts toward −o2: pitch θ > 0 = −Δθ.
    const ReferenceModel model(CircularOrbit(kPi / 4));
    const ReferenceSample s = model.At(0.0);
    EXPECT_LT(s.dlon_rad, 0.0);
    EXPECT_GT(s.geometric.pitch_rad, 0.0);
    EXPECT_NEAR(s.geometric.pitch_rad, s.paper.pitch_rad, 1e-3 * std::abs(s.paper.pitch_rad));
  }
}

TEST(ReferenceTest, PaperReferencesAgreeWithTheGeometricReferenceOverADay) {
  for (bool eccentric : {false, true}) {
    SCOPED_TRACE(eccentric ? "paper's orbit, e = 7e-5" : "same orbit, e = 0");
    sim::OrbitParams orbit = PaperOrbit();
    if (!eccentric) orbit.elements.e = 0.0;
    const ReferenceModel model(orbit);
    const double g = NadirGain(orbit.elements.a_m);
    const double e = orbit.elements.e;
    double max_roll_paper = 0.0, max_roll_geo = 0.0, max_yaw_paper = 0.0, max_yaw_geo = 0.0;
    for (double t = 0.0; t <= 86400.0; t += 600.0) {
      SCOPED_TRACE(::testing::Message() << "t = " << t << " s");
      const ReferenceSample s = model.At(t);
      const Attitude321& p = s.paper;
      const Attitude321& q = s.geometric;
      // Roll: Eq. 5 is exact for the latitude offset; what is left is the radius
      // variation ae and O(i³) frame effects.
      EXPECT_NEAR(q.roll_rad, p.roll_rad, rad(1e-4));
      if (std::abs(p.roll_rad) > rad(1e-4)) {
        EXPECT_EQ(Sign(q.roll_rad), Sign(p.roll_rad));
      }
      // Yaw: Eq. 7 is first order in i; the neglected terms are O(i³) (7e-6 rad found).
      EXPECT_NEAR(q.yaw_rad, p.yaw_rad, std::pow(kI, 3));
      if (std::abs(p.yaw_rad) > std::pow(kI, 3)) {
        EXPECT_EQ(Sign(q.yaw_rad), Sign(p.yaw_rad));
      }
      // Pitch: the paper takes u = ω + ν (true) while the station moves with the mean
      // anomaly, so the target lags by ν − M ≈ 2e sin M: an extra pitch g·(ν − M),
      // up to g·2e = 0.0014° at e = 7e-5, as large as half the pitch reference itself.
      const sim::OrbitElements el = model.ElementsAt(t);
      const double nu_minus_M = std::remainder(el.nu_rad - sim::TrueToMeanAnomaly(el.nu_rad, e),
                                               kTwoPi);
      EXPECT_NEAR(q.pitch_rad, p.pitch_rad + g * nu_minus_M, rad(1e-5));
      EXPECT_LT(std::abs(q.pitch_rad - p.pitch_rad), g * 2.0 * e * 1.01 + rad(1e-5));
      if (std::abs(p.pitch_rad) > g * 2.0 * e + rad(1e-5)) {
        EXPECT_EQ(Sign(q.pitch_rad), Sign(p.pitch_rad));
      }
      max_roll_paper = std::max(max_roll_paper, std::abs(p.roll_rad));
      max_roll_geo = std::max(max_roll_geo, std::abs(q.roll_rad));
      max_yaw_paper = std::max(max_yaw_paper, std::abs(p.yaw_rad));
      max_yaw_geo = std::max(max_yaw_geo, std::abs(q.yaw_rad));
    }
    // Amplitudes: roll ≈ (re/(a − re))·i, yaw ≈ i.
    EXPECT_NEAR(max_roll_geo, max_roll_paper, rad(1e-4));
    EXPECT_NEAR(max_roll_geo, g * kI, 2e-3 * g * kI);
    EXPECT_NEAR(max_yaw_geo, max_yaw_paper, std::pow(kI, 3));
    EXPECT_NEAR(max_yaw_geo, kI, 2e-3 * kI);
  }
}

TEST(ReferenceTest, PaperRateIsTheTimeDerivative) {
  const ReferenceModel model(PaperOrbit());
  const double g = NadirGain(PaperOrbit().elements.a_m);
  for (double t = 0.0; t <= 86400.0; t += 1800.0) {
    const ReferenceSample s = model.At(t);
    const sim::OrbitElements el = model.ElementsAt(t);
    const double q = 1.0 + el.e * std::cos(el.nu_rad);
    const double u_dot = sim::MeanMotion(el.a_m) * q * q / std::pow(1.0 - el.e * el.e, 1.5);
    // ψ_ref = −i cos u exactly, so ψ̇_ref = i sin u · u̇ (central-difference error ~ (ω0 h)²/6).
    EXPECT_NEAR(s.paper_rate.yaw_rad, kI * std::sin(s.u_rad) * u_dot, 1e-6 * kI * u_dot);
    // Small-angle: φ_ref ≈ −g i sin u, θ_ref ≈ g (i²/4) sin 2u.
    EXPECT_NEAR(s.paper_rate.roll_rad, -g * kI * std::cos(s.u_rad) * u_dot,
                1e-3 * g * kI * u_dot);
    EXPECT_NEAR(s.paper_rate.pitch_rad, g * kI * kI / 2.0 * std::cos(2 * s.u_rad) * u_dot,
                2e-3 * g * kI * kI / 2.0 * u_dot);
  }
}

TEST(ReferenceTest, TimeSinceNodeIsEq8AndStaysWithinOneRevolution) {
  const ReferenceModel model(PaperOrbit());
  EXPECT_NEAR(model.TimeSinceNode(0.0), (rad(23.05) + rad(20.094)) / kEarthRate_rad_s, 1e-9);
  EXPECT_NEAR(model.TimeSinceNode(0.0), 10326.29, 0.01);
  double prev = model.TimeSinceNode(0.0);
  int wraps = 0;
  for (double t = 60.0; t <= 3 * 86400.0; t += 60.0) {
    const double tn = model.TimeSinceNode(t);
    ASSERT_GE(tn, 0.0);
    ASSERT_LT(tn, kTwoPi / kEarthRate_rad_s);
    if (tn < prev) {
      ++wraps;
    } else {
      EXPECT_NEAR(tn - prev, 60.0, 0.1);  // advances with time (ν̇/ω0 ≈ 1)
    }
    prev = tn;
  }
  EXPECT_EQ(wraps, 3);
  EXPECT_EQ(model.At(1234.0).t_node_s, model.TimeSinceNode(1234.0));
}

TEST(ReferenceTest, NextNodesLandOnTheEquatorCrossings) {
  const ReferenceModel model(PaperOrbit());
  const double period = kTwoPi / sim::MeanMotion(PaperOrbit().elements.a_m);
  for (double t : {0.0, 5000.0, 40000.0, 75000.0, 200000.0}) {
    SCOPED_TRACE(::testing::Message() << "from t = " << t);
    const double asc = model.NextAscendingNode(t);
    EXPECT_GT(asc, t);
    EXPECT_LE(asc - t, period);
    // z goes from − to + (northbound); accurate to well under a second.
    EXPECT_LT(model.StateAt(asc - 1.0).r_m.z(), 0.0);
    EXPECT_GT(model.StateAt(asc + 1.0).r_m.z(), 0.0);
    const sim::CartesianState at_asc = model.StateAt(asc);
    EXPECT_LT(std::abs(at_asc.r_m.z()), 1e-3 * std::abs(at_asc.v_m_s.z()));  // < 1 ms
    const double desc = model.NextDescendingNode(t);
    EXPECT_GT(desc, t);
    EXPECT_LE(desc - t, period);
    EXPECT_GT(model.StateAt(desc - 1.0).r_m.z(), 0.0);
    EXPECT_LT(model.StateAt(desc + 1.0).r_m.z(), 0.0);
    EXPECT_NEAR(std::abs(asc - desc), 0.5 * period, 20.0);
    // From the node itself, the next one is a revolution later.
    EXPECT_NEAR(model.NextAscendingNode(asc), asc + period, 1e-3);
    // Eq. 8 just after the node is nearly zero (a few seconds of e and ω0 ≠ n).
    EXPECT_LT(model.TimeSinceNode(asc + 1e-3), 10.0);
  }
}

TEST(ReferenceTest, RejectsAnOrbitThatIsNotAnEllipseAboveTheEarth) {
  sim::OrbitParams bad = PaperOrbit();
  bad.elements.e = 1.2;
  EXPECT_THROW(ReferenceModel{bad}, std::invalid_argument);
  bad = PaperOrbit();
  bad.elements.a_m = 1000e3;
  EXPECT_THROW(ReferenceModel{bad}, std::invalid_argument);
  EXPECT_THROW(ReferenceModel(PaperOrbit(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::control
