// Issue 14's service facts on the paper's closed loops (the real scenario files): on Fig. 9
// the beam error is the boresight error seen from the altitude, (a − re)·tan ε, and yaw does
// not move the beam centre; the polarization error exceeds 1° on Fig. 5 (yaw not tracked)
// and stays below 0.5° on Fig. 9 after settling; summary.json's "service" is filled.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/session.hpp"
#include "control/target_reference.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/earth.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {
namespace {

std::string Scenario(const std::string& name) {
  return std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/" + name + ".lua";
}

constexpr double kThreeDays = 3 * 86400.0;

struct ServiceRun {
  explicit ServiceRun(const std::string& name) : session(LoadScenarioFile(Scenario(name))) {
    const control::AdvanceResult r = session.AdvanceTo(kThreeDays);
    EXPECT_TRUE(r.ok()) << r.message;
  }
  control::TelemetryHistory::WindowStats LastDay(control::Channel c) const { return session.history().Stats(c, 86400.0); }
  control::Session session;
};

TEST(ServiceFigures, Fig9BeamErrorIsTheBoresightErrorTimesAltitudeAndYawDoesNotMoveIt) {
  const ServiceRun run("paper_fig9");
  const service::ServiceModel& model = run.session.service().model();
  const sim::OrbitParams& orbit = run.session.scenario().orbit;
  const control::TargetReference exact(orbit, model.target_lat_rad(), model.target_lon_rad());
  const control::TelemetryHistory& h = run.session.history();
  double sum_ratio = 0.0, worst_ratio = 0.0, max_km = 0.0;
  long n = 0;
  for (size_t i = h.LowerBound(2 * 86400.0); i < h.size(); i += 15) {
    const control::FrameRecord& r = h[i];
    const double t = r[control::kChT];
    const control::Attitude321 truth{rad(r[control::kChRoll]), rad(r[control::kChPitch]), rad(r[control::kChYaw])};
    const control::Attitude321 ref = exact.At(t, model.ephemeris().EciAt(t));
    // 3-2-1 with yaw last about x: the boresight −x depends on pitch and roll only.
    const double d_roll = truth.roll_rad - ref.roll_rad;
    const double d_pitch = (truth.pitch_rad - ref.pitch_rad) * std::cos(truth.roll_rad);
    const double eps = std::hypot(d_roll, d_pitch);
    const sim::CartesianState s = model.ephemeris().EciAt(t);
    const Eigen::Vector3d sat = model.ephemeris().ItrsFromInertial(t) * s.r_m;
    const double altitude = (sat - model.target_ecef()).norm();
    const double expected_km = altitude * std::tan(eps) / 1e3;
    const service::BeamSample b = model.Beam(t, s, truth);
    EXPECT_NEAR(b.beam_error_km, r[control::kChBeamErr], 1e-3);  // what the run recorded
    control::Attitude321 no_yaw = truth;
    no_yaw.yaw_rad = 0.0;
    EXPECT_NEAR(model.Beam(t, s, no_yaw).beam_error_km, b.beam_error_km, 1e-6) << t;
    if (eps > rad(0.01)) {
      const double ratio = b.beam_error_km / expected_km;
      sum_ratio += ratio;
      worst_ratio = std::max(worst_ratio, std::abs(ratio - 1.0));
      ++n;
    }
    max_km = std::max(max_km, b.beam_error_km);
  }
  ASSERT_GT(n, 100);
  std::printf("fig9 day 3: beam error max %.2f km; beam/((a-re) tan eps) mean %.4f, worst |ratio-1| %.4f over %ld frames\n",
              max_km, sum_ratio / static_cast<double>(n), worst_ratio, n);
  EXPECT_NEAR(sum_ratio / static_cast<double>(n), 1.0, 0.01);
  EXPECT_LT(worst_ratio, 0.03);
  const control::TelemetryHistory::WindowStats pol = run.LastDay(control::kChPolErr);
  std::printf("fig9 day 3: pol error rms %.3f max %.3f deg; EIRP loss max %.4f dB; beam error rms %.2f km\n", pol.rms,
              pol.max_abs, run.LastDay(control::kChEirpLoss).max_abs, run.LastDay(control::kChBeamErr).rms);
  EXPECT_LT(pol.max_abs, 0.5);
  // summary.json's "service" says the same from settle_s on.
  const nlohmann::json j = run.session.service().Summary();
  EXPECT_NEAR(j["window_start_s"].get<double>(), run.session.scenario().tolerances.settle_s, 2.0);
  EXPECT_LT(j["truth"]["pol_error_deg"]["max_abs"].get<double>(), 0.5);
  EXPECT_LT(j["stations"]["seoul_9m"]["loss_dB"]["max"].get<double>(), 0.2);
  EXPECT_GT(j["stations"]["seoul_1m2"]["loss_dB"]["max"].get<double>(), 3.0);
}

TEST(ServiceFigures, Fig5PolarizationTurnsWithTheUntrackedYaw) {
  const ServiceRun run("paper_fig5");
  const control::TelemetryHistory::WindowStats pol = run.LastDay(control::kChPolErr);
  const control::TelemetryHistory::WindowStats yaw = run.LastDay(control::kChYawErr);
  std::printf("fig5 day 3: pol error rms %.3f max %.3f deg (yaw error max %.3f deg); beam error rms %.2f km\n", pol.rms,
              pol.max_abs, yaw.max_abs, run.LastDay(control::kChBeamErr).rms);
  EXPECT_GT(pol.max_abs, 1.0);
  // At the sub-satellite target the polarization turns with the yaw error about the boresight.
  EXPECT_NEAR(pol.max_abs, yaw.max_abs, 0.25 * yaw.max_abs);
}

}  // namespace
}  // namespace tiltops::scripting
