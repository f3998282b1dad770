// Facts about the ground's orbit knowledge apart from the truth (control/orbit_knowledge,
// Session::UpdateOrbitKnowledge): with the ground's inclination 0.02° off, the ground steers
// to the wrong reference and the pointing error against the truth orbit shows it — the yaw
// reference error is δi cos u (Eq. 7), the roll one k δi sin u (Eq. 5) — until an orbit
// update replaces the knowledge; the truth orbit never changes.
#include "control/orbit_knowledge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

struct Pointing {
  double roll_max_deg = 0.0, yaw_max_deg = 0.0;
  double roll_rms_deg = 0.0, yaw_rms_deg = 0.0;
  // Once-a-day part of the error, least squares on [1, cos u, sin u] (u = ω0 t_node): the
  // signature of an inclination error (yaw ∝ cos u, roll ∝ sin u).
  double yaw_cos_deg = 0.0, roll_sin_deg = 0.0;
};

Eigen::Vector3d FitDaily(const std::vector<double>& u, const std::vector<double>& y) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(u.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(u.size()));
  for (std::size_t k = 0; k < u.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    A(r, 0) = 1.0;
    A(r, 1) = std::cos(u[k]);
    A(r, 2) = std::sin(u[k]);
    b(r) = y[k];
  }
  return A.colPivHouseholderQr().solve(b);
}

// Pointing errors (truth attitude − the truth orbit's reference) over [t0, t1].
Pointing Measure(const Session& s, double t0, double t1) {
  Pointing p;
  int n = 0;
  std::vector<double> u, yaw, roll;
  // The history keeps a rolling window: start at the first retained frame from t0 on.
  for (std::size_t k = s.history().LowerBound(t0); k < s.history().size(); ++k) {
    const FrameRecord& r = s.history()[k];
    if (r[kChT] < t0 || r[kChT] > t1) continue;
    p.roll_max_deg = std::max(p.roll_max_deg, std::abs(r[kChRollErr]));
    p.yaw_max_deg = std::max(p.yaw_max_deg, std::abs(r[kChYawErr]));
    p.roll_rms_deg += r[kChRollErr] * r[kChRollErr];
    p.yaw_rms_deg += r[kChYawErr] * r[kChYawErr];
    u.push_back(kEarthRate_rad_s * r[kChTNode]);
    yaw.push_back(r[kChYawErr]);
    roll.push_back(r[kChRollErr]);
    ++n;
  }
  p.yaw_cos_deg = FitDaily(u, yaw)(1);
  p.roll_sin_deg = FitDaily(u, roll)(2);
  p.roll_rms_deg = std::sqrt(p.roll_rms_deg / n);
  p.yaw_rms_deg = std::sqrt(p.yaw_rms_deg / n);
  return p;
}

TEST(OrbitKnowledge, TruthOffsetAndEpochMove) {
  sim::OrbitParams o;
  o.epoch_unix_s = 1773964800.0;
  o.elements = {42166.9e3, 0.00007, rad(2.0), rad(235.28), rad(23.05), rad(20.094)};
  const sim::OrbitParams t = ApplyTruthOffset(o, {rad(0.02), 0.0, 1000.0, 0.0});
  EXPECT_NEAR(t.elements.i_rad - o.elements.i_rad, rad(0.02), 1e-15);
  EXPECT_DOUBLE_EQ(t.elements.a_m - o.elements.a_m, 1000.0);
  // A message one day later, moved back to the scenario epoch, is the same orbit.
  sim::OrbitParams msg = o;
  msg.epoch_unix_s += 86400.0;
  msg.elements = sim::PropagateElements(o.elements, 86400.0);
  const sim::OrbitParams back = KnowledgeAtScenarioEpoch(msg, o);
  EXPECT_NEAR(std::remainder(back.elements.nu_rad - o.elements.nu_rad, 2 * kPi), 0.0, 1e-10);
  msg.epoch_unix_s += 20.0 * 365.25 * 86400.0;
  EXPECT_THROW(KnowledgeAtScenarioEpoch(msg, o), std::invalid_argument);
}

TEST(OrbitKnowledge, InclinationErrorIsVisibleUntilTheUpdate) {
  sim::Scenario sc = testing::KoreasatScenario();
  sc.initial.roll_rad = sc.initial.yaw_rad = sc.initial.pitch_rad = 0.0;
  sc.truth_orbit.i_rad = rad(0.02);  // the truth is 0.02° more inclined than the ground thinks
  const double day = 86400.0;
  sim::Scenario exact = sc;
  exact.truth_orbit = {};
  Session baseline(exact);
  // The first two days are the attitude's settling from the initial estimate; day 4 is steady.
  ASSERT_TRUE(baseline.AdvanceTo(4.0 * day).ok());
  const Pointing base = Measure(baseline, 3.0 * day, 4.0 * day);
  Session s(sc);
  // The references differ by Eq. 7's δi cos u in yaw and Eq. 5's ≈ k δi sin u in roll.
  double dyaw = 0.0, droll = 0.0;
  for (double t = 0.0; t < day; t += 600.0) {
    dyaw = std::max(dyaw, std::abs(s.reference().PaperAt(t).yaw_rad - s.truth_reference().PaperAt(t).yaw_rad));
    droll = std::max(droll, std::abs(s.reference().PaperAt(t).roll_rad - s.truth_reference().PaperAt(t).roll_rad));
  }
  EXPECT_NEAR(deg(dyaw), 0.02, 2e-4);
  EXPECT_NEAR(deg(droll), 0.02 * kEarthRadius_m / (sc.orbit.elements.a_m - kEarthRadius_m), 2e-4);
  ASSERT_TRUE(s.AdvanceTo(4.0 * day).ok());
  const Pointing before = Measure(s, 3.0 * day, 4.0 * day);
  // The truth orbit: an OPM-like product at the current time.
  sim::OrbitParams od = ApplyTruthOffset(sc.orbit, sc.truth_orbit);
  od.epoch_unix_s = sc.orbit.epoch_unix_s + 4.0 * day;
  od.epoch_utc = "2026-03-24T00:00:00Z";
  od.elements = sim::PropagateElements(od.elements, 4.0 * day);
  s.UpdateOrbitKnowledge(od, "test");
  EXPECT_EQ(s.orbit_updates(), 1);
  EXPECT_NEAR(s.reference().ElementsAt(0.0).i_rad, s.truth_reference().ElementsAt(0.0).i_rad, 1e-12);
  ASSERT_TRUE(s.AdvanceTo(6.0 * day).ok());
  const Pointing after = Measure(s, 5.0 * day, 6.0 * day);
  RecordProperty("yaw_max_before_deg", std::to_string(before.yaw_max_deg));
  RecordProperty("yaw_max_after_deg", std::to_string(after.yaw_max_deg));
  std::printf("exact knowledge, day 4: roll max %.4f rms %.4f, yaw max %.4f rms %.4f deg; "
              "daily parts: yaw %+.4f cos u, roll %+.4f sin u deg\n",
              base.roll_max_deg, base.roll_rms_deg, base.yaw_max_deg, base.yaw_rms_deg,
              base.yaw_cos_deg, base.roll_sin_deg);
  std::printf("knowledge error: daily parts yaw %+.4f cos u, roll %+.4f sin u deg; after the "
              "update: yaw %+.4f cos u, roll %+.4f sin u deg\n",
              before.yaw_cos_deg, before.roll_sin_deg, after.yaw_cos_deg, after.roll_sin_deg);
  std::printf("0.02 deg inclination knowledge error, day 4: roll max %.4f rms %.4f, yaw max %.4f rms %.4f deg;"
              "\nafter the update at day 4, day 6: roll max %.4f rms %.4f, yaw max %.4f rms %.4f deg\n",
              before.roll_max_deg, before.roll_rms_deg, before.yaw_max_deg, before.yaw_rms_deg,
              after.roll_max_deg, after.roll_rms_deg, after.yaw_max_deg, after.yaw_rms_deg);
  // The yaw reference is off by δi cos u: the ground's yaw tracking carries ≈ 0.02° of it.
  // The ground steers to the believed orbit: the truth's yaw error carries +δi cos u and its
  // roll error k δi sin u on top of the tracking noise (the exact-knowledge run's own daily
  // parts are subtracted).
  const double k = kEarthRadius_m / (sc.orbit.elements.a_m - kEarthRadius_m);
  EXPECT_NEAR(before.yaw_cos_deg - base.yaw_cos_deg, 0.02, 0.004);
  EXPECT_NEAR(before.roll_sin_deg - base.roll_sin_deg, k * 0.02, 0.001);
  // After the update the pivot pairs put the roll back on the true reference at once. The
  // yaw part is an inertially fixed momentum offset (the believed orbit normal's) of 0.02°,
  // inside the torquer's 0.05° dead band: it stays until the error next crosses the band.
  EXPECT_NEAR(after.roll_sin_deg - base.roll_sin_deg, 0.0, 0.001);
  EXPECT_LT(std::abs(after.yaw_cos_deg), deg(sc.control.torquer.threshold_rad));
}

TEST(OrbitKnowledge, WithoutOffsetTheErrorsAreAgainstTheSameReference) {
  sim::Scenario sc = testing::KoreasatScenario();
  Session s(sc);
  ASSERT_TRUE(s.AdvanceTo(600.0).ok());
  const FrameRecord& r = s.history().latest();
  EXPECT_DOUBLE_EQ(r[kChYawErr], r[kChYaw] - r[kChYawRef]);
  EXPECT_DOUBLE_EQ(r[kChRollErr], r[kChRoll] - r[kChRollRef]);
}

}  // namespace
}  // namespace tiltops::control

namespace tiltops::control {
namespace {

TEST(OrbitKnowledge, OperatorOrbitUpdateReadsAnOpm) {
  sim::Scenario sc = testing::KoreasatScenario();
  sc.truth_orbit.i_rad = rad(0.02);
  Session s(sc);
  ASSERT_TRUE(s.AdvanceTo(60.0).ok());
  const std::string dir = std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/";
  const OperatorResult bad = ExecuteOperatorLine(s, "orbit update " + dir + "no_such.opm", nullptr);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("cannot open"), std::string::npos) << bad.message;
  EXPECT_FALSE(ExecuteOperatorLine(s, "orbit update notes.txt", nullptr).ok);
  EXPECT_FALSE(ExecuteOperatorLine(s, "orbit refresh x.opm", nullptr).ok);
  const OperatorResult ok = ExecuteOperatorLine(s, "orbit update " + dir + "koreasat_116e.opm", nullptr);
  ASSERT_TRUE(ok.ok) << ok.message;
  EXPECT_EQ(s.orbit_updates(), 1);
  // (The OPM's EME2000 state precessed to its own epoch, an hour after the scenario's: 0.002″.)
  EXPECT_NEAR(deg(s.reference().ElementsAt(0.0).i_rad), 2.0, 1e-6);
  // The truth never changes.
  EXPECT_NEAR(deg(s.truth_reference().ElementsAt(0.0).i_rad), 2.02, 1e-12);
}

}  // namespace
}  // namespace tiltops::control
