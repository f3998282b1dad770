// Facts about runs that fly the secular model (issue 13: orbit.model = "secular"): the
// ground's and the truth's references follow sim/secular_drift day after day, the summary's
// orbit log records each day's inclination and pivot need, the knowledge of an update is
// propagated from its own epoch, and each command says which knowledge it was planned with.
// Two-body stays what it was.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "sim/earth_orientation.hpp"

#include "control/orbit_knowledge.hpp"
#include "control/orbit_log.hpp"
#include "control/session.hpp"
#include "control/target_reference.hpp"
#include "sim/koreasat_model.hpp"
#include "sim/orbit.hpp"
#include "sim/secular_drift.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

constexpr double kDay = 86400.0;

sim::Scenario Secular() {
  sim::Scenario sc = testing::KoreasatScenario();
  sc.orbit.model = sim::OrbitModel::kSecular;
  sc.orbit.slot_lon_rad = rad(116.0);
  return sc;
}

// i and Ω of date from sim/secular_drift's own integration, daily from the epoch.
std::vector<std::pair<double, double>> Independent(const sim::OrbitParams& o, double days) {
  std::vector<std::pair<double, double>> out;
  for (const sim::SecularSample& s :
       // The elements are of the epoch's mean equator; the model integrates in EME2000.
       sim::PropagateOrbitNormal(sim::MeanOfDateFromEme2000(sim::TtSecondsSinceJ2000(o.epoch_unix_s)).transpose() *
                                     sim::OrbitNormal(o.elements.i_rad, o.elements.raan_rad), o.epoch_unix_s,
                                 o.epoch_unix_s + days * kDay, o.elements.a_m, kDay)) {
    double i = 0.0, raan = 0.0;
    sim::InclinationAndNode(sim::NormalOfDate(s.w, s.t_unix_s), i, raan);
    out.emplace_back(i, raan);
  }
  return out;
}

TEST(SecularRun, ReferencesFollowTheSecularDriftFor60Days) {
  const sim::Scenario sc = Secular();
  Session s(sc);
  ASSERT_NE(s.reference().secular(), nullptr);
  ASSERT_NE(s.truth_reference().secular(), nullptr);
  const auto expected = Independent(sc.orbit, 60.0);
  double worst_i = 0.0, worst_raan = 0.0;
  for (std::size_t d = 0; d < expected.size(); ++d) {
    const double t = static_cast<double>(d) * kDay;
    for (const ReferenceModel* ref : {&s.reference(), &s.truth_reference()}) {
      const sim::OrbitElements el = ref->ElementsAt(t);
      worst_i = std::max(worst_i, std::abs(deg(el.i_rad - expected[d].first)));
      worst_raan = std::max(worst_raan, std::abs(deg(std::remainder(el.raan_rad - expected[d].second, 2 * kPi))));
    }
  }
  EXPECT_LT(worst_i, 1e-4);
  EXPECT_LT(worst_raan, 1e-3);
  // It is a drift, not a constant: the inclination of date moves by > 0.02 deg in 60 days and
  // the node regresses; the day's geometry moves with the node (the ascending node comes at
  // another time of the sidereal day).
  const double i0 = deg(s.reference().ElementsAt(0.0).i_rad), i60 = deg(s.reference().ElementsAt(60 * kDay).i_rad);
  EXPECT_GT(std::abs(i60 - i0), 0.02) << i0 << " -> " << i60;
  // Against the two-body orbit of the same epoch state: the node crossing 60 days on comes
  // ΔΩ/n earlier when Ω falls (u = l − Ω: the mean longitude keeps its pace while the node moves).
  Session two_body(testing::KoreasatScenario());
  const double node_secular = s.reference().NextAscendingNode(60 * kDay);
  const double node_two_body = two_body.reference().NextAscendingNode(60 * kDay);
  const double d_raan = std::remainder(s.reference().ElementsAt(60 * kDay).raan_rad - s.reference().ElementsAt(0.0).raan_rad, 2 * kPi);
  // (relative to the same difference at the epoch, where the frames of date and J2000 differ)
  const double d_node0 = std::remainder(s.reference().NextAscendingNode(0.0) - two_body.reference().NextAscendingNode(0.0), kSiderealDay_s);
  const double d_node = std::remainder(node_secular - node_two_body, kSiderealDay_s) - d_node0;
  std::printf("60 d: i %.4f -> %.4f deg, node moved %+.3f deg, node crossing %+.0f s from two-body\n", i0, i60,
              deg(d_raan), d_node);
  EXPECT_GT(std::abs(deg(d_raan)), 1.0);
  const double n = sim::MeanMotion(sc.orbit.elements.a_m);
  // u = l − Ω grows as Ω falls: the node comes ΔΩ/n earlier; and the station-kept l keeps
  // the Earth's pace ω⊕ where the two-body l of an a 2.7 km high keeps n: (ω⊕ − n)·t more.
  const double node_expected = (d_raan - (kEarthRate_rad_s - n) * 60 * kDay) / n;
  EXPECT_NEAR(d_node / node_expected, 1.0, 0.2) << node_expected;
  // Two-body: no drift at all.
  EXPECT_EQ(two_body.reference().secular(), nullptr);
  const sim::OrbitElements e60 = two_body.reference().ElementsAt(60 * kDay);
  const sim::OrbitElements k60 = sim::PropagateElements(testing::KoreasatScenario().orbit.elements, 60 * kDay);
  EXPECT_EQ(e60.i_rad, k60.i_rad);
  EXPECT_EQ(e60.nu_rad, k60.nu_rad);
}

TEST(SecularRun, OrbitLogRecordsEachDaysInclinationAndPivotNeed) {
  const sim::Scenario sc = Secular();
  const Session s(sc);
  OrbitLog log;
  // Frames every 60 s over 3 days, the pivot telemetry a made-up ±1 deg sine.
  for (double t = 0.0; t < 3 * kDay; t += 60.0) log.OnFrame(t, s.reference(), rad(std::sin(t / 5000.0)));
  ASSERT_EQ(log.days().size(), 3u);
  const double k = kEarthRadius_m / (sc.orbit.elements.a_m - kEarthRadius_m);
  for (const OrbitDay& d : log.days()) {
    EXPECT_NEAR(d.i_deg, deg(s.reference().ElementsAt(d.t_s).i_rad), 1e-12);
    // The pivot with the momentum on target swings ±(1 + k) i (docs/design.md).
    EXPECT_NEAR(d.pivot_needed_deg / ((1.0 + k) * d.i_deg), 1.0, 0.01) << d.day;
    EXPECT_NEAR(d.pivot_flown_deg, 1.0, 1e-3);
  }
  const auto j = log.ToJson("secular");
  EXPECT_EQ(j["model"], "secular");
  EXPECT_EQ(j["days"].size(), 3u);
  EXPECT_EQ(j["days"][1][0], 2);
}

// A beam aimed off the sub-satellite point (issue 14's service.target) is followed on the
// secular orbit, from the ground's knowledge, and keeps being followed after an update.
TEST(SecularRun, ATargetIsFollowedOnTheSecularOrbitAndThroughAnUpdate) {
  sim::Scenario sc = Secular();
  sc.service.target_given = true;
  sc.service.target_lat_rad = rad(37.5);
  sc.service.target_lon_rad = rad(127.0);
  Session s(sc);
  ASSERT_TRUE(s.reference().follows_target());
  const TargetReference seoul(sc.orbit, sc.service.target_lat_rad, sc.service.target_lon_rad);
  const double t = 60 * kDay + 5000.0;
  const Attitude321 followed = s.reference().PaperAt(t);
  const Attitude321 secular = seoul.At(t, s.reference().StateAt(t));
  const Attitude321 two_body = seoul.At(t, sim::ElementsToState(sim::PropagateElements(sc.orbit.elements, t)));
  EXPECT_NEAR(followed.roll_rad, secular.roll_rad, 1e-12);
  EXPECT_NEAR(followed.yaw_rad, secular.yaw_rad, 1e-12);
  // 60 days of drift move the geometry by more than the noise of the pointing.
  EXPECT_GT(deg(std::abs(two_body.roll_rad - secular.roll_rad) + std::abs(two_body.yaw_rad - secular.yaw_rad)), 0.005);
  sim::OrbitParams od = sc.orbit;
  od.epoch_unix_s += 10 * kDay;
  od.epoch_utc = "2026-03-30T00:00:00Z";
  s.UpdateOrbitKnowledge(od, "test");
  EXPECT_TRUE(s.reference().follows_target()) << "an orbit update keeps the target";
  const Attitude321 after = s.reference().PaperAt(t);
  EXPECT_NEAR(after.roll_rad, seoul.At(t, s.reference().StateAt(t)).roll_rad, 1e-12);
}

TEST(SecularRun, AnUpdateIsPropagatedFromItsOwnEpochAndCommandsSayWhichKnowledge) {
  const sim::Scenario sc = Secular();
  Session s(sc);
  CommandRequest r;
  r.kind = CommandKind::kPivotPair;
  r.t_tag = 3600.0;
  r.rate = rad(0.001);
  ASSERT_TRUE(s.Submit(r).ok);
  EXPECT_EQ(s.orbit_knowledge_id(), "K0 scenario " + sc.orbit.epoch_utc);
  // An orbit-determination product 10 days on: the truth's secular elements then, of date.
  sim::OrbitParams od = sc.orbit;
  od.epoch_unix_s += 10 * kDay;
  od.epoch_utc = "2026-03-30T00:00:00Z";
  double i = 0.0, raan = 0.0;
  sim::InclinationAndNode(sim::NormalOfDate(s.truth_reference().secular()->NormalEme2000At(od.epoch_unix_s), od.epoch_unix_s),
                          i, raan);
  od.elements.i_rad = i;
  od.elements.raan_rad = raan;
  s.UpdateOrbitKnowledge(od, "test");
  EXPECT_EQ(s.orbit_knowledge_id(), "K1 test 2026-03-30T00:00:00Z");
  ASSERT_NE(s.reference().secular(), nullptr);
  EXPECT_EQ(s.reference().secular()->epoch_unix_s(), od.epoch_unix_s);
  // From its epoch on, the knowledge's inclination vector is the truth's to the integration's
  // accuracy (both are the same drift, started 10 days apart on the same normal).
  for (double t : {10 * kDay, 20 * kDay, 40 * kDay}) {
    EXPECT_NEAR(deg(s.reference().ElementsAt(t).i_rad), deg(s.truth_reference().ElementsAt(t).i_rad), 1e-6);
  }
  r.t_tag = 7200.0;
  ASSERT_TRUE(s.Submit(r).ok);
  int k0 = 0, k1 = 0;
  for (const Command* c : s.queue().Upcoming()) {
    if (c->kind != CommandKind::kPivotPair) continue;
    (c->t_tag == 3600.0 ? k0 : k1) = c->orbit_knowledge + 10;
  }
  EXPECT_EQ(k0, 10);  // planned with K0
  EXPECT_EQ(k1, 11);  // planned with K1
}

TEST(SecularRun, OneDayFliesWithThePointingOfATwoBodyDay) {
  // The ground loop alone for a day on the secular orbit: the control tracks the drifting
  // reference as it tracks the fixed one, and the day is logged.
  sim::Scenario sc = Secular();
  sc.initial.roll_rad = sc.initial.yaw_rad = sc.initial.pitch_rad = 0.0;
  Session s(sc);
  ASSERT_TRUE(s.AdvanceTo(kDay + 60.0).ok());
  ASSERT_EQ(s.orbit_log().days().size(), 2u);
  EXPECT_NEAR(s.orbit_log().days()[1].i_deg, deg(s.reference().ElementsAt(kDay).i_rad), 1e-3);
  const auto pitch = s.history().Stats(kChPitchErr, 12 * 3600.0);
  EXPECT_LT(pitch.rms, 0.01);
  const std::string summary = s.SummaryJson(1.0);
  EXPECT_NE(summary.find("\"orbit\": {\"model\": \"secular\""), std::string::npos);
}

}  // namespace
}  // namespace tiltops::control
