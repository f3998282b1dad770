// The paper's figures as facts, on the real scenario files and the full nonlinear
// closed loop: 4 simulated days, errors over the last 24 h (Figs. 5 and 9), and the EKF's
// convergence (Fig. 8).
#include <gtest/gtest.h>

#include <cmath>

#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {
namespace {

std::string Scenario(const std::string& name) {
  return std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/" + name + ".lua";
}

struct ClosedLoopRun {
  explicit ClosedLoopRun(const std::string& name, double duration) : session(LoadScenarioFile(Scenario(name))) {
    const control::AdvanceResult r = session.AdvanceTo(duration);
    EXPECT_TRUE(r.ok()) << r.message;
  }
  control::TelemetryHistory::WindowStats Last24h(control::Channel c) const {
    return session.history().Stats(c, 86400.0);
  }
  control::Session session;
};

constexpr double kFourDays = 4 * 86400.0;

TEST(PaperFigures, Fig5PitchAndRollTrackButYawCannotWithoutTheTorquer) {
  const ClosedLoopRun run("paper_fig5", kFourDays);
  EXPECT_LT(run.Last24h(control::kChPitchErr).rms, 0.002);
  EXPECT_LT(run.Last24h(control::kChRollErr).max_abs, 0.3);
  // The paper's point: the pivot moves the body, not the momentum; only a torque can make
  // the momentum follow the ±2° yaw reference.
  EXPECT_GT(run.Last24h(control::kChYawErr).rms, 0.5);
  EXPECT_EQ(run.Last24h(control::kChTorquer).max_abs, 0.0);
}

TEST(PaperFigures, Fig9AllThreeAxesTrackOnTheEstimatedAttitude) {
  const ClosedLoopRun run("paper_fig9", kFourDays);
  EXPECT_LT(run.Last24h(control::kChYawErr).max_abs, 0.4);
  EXPECT_LT(run.Last24h(control::kChRollErr).max_abs, 0.35);
  EXPECT_LT(run.Last24h(control::kChPitchErr).rms, 0.005);
  // The yaw reference really is ±2° (i = 2°) and the pivot stays inside its travel.
  EXPECT_NEAR(run.Last24h(control::kChYawRef).max_abs, 2.0, 0.05);
  const double limit = run.session.scenario().spacecraft.pivot_max_rad * 180.0 / M_PI;
  EXPECT_LT(run.session.history().Stats(control::kChPivot, kFourDays).max_abs, limit);
  // Nothing was rejected on the way.
  for (const control::Command& c : run.session.queue().retained()) {
    EXPECT_NE(c.state, control::CommandState::kRejected) << "#" << c.id << " " << c.reason;
  }
}

TEST(PaperFigures, Fig8EstimatorConvergesRollPitchFastYawSlower) {
  const ClosedLoopRun run("paper_fig8", 2 * 3600.0);
  const control::TelemetryHistory& h = run.session.history();
  auto at = [&](double t) { return h[h.LowerBound(t)]; };
  // Roll and pitch within minutes (they are measured): inside 0.01° after 5 min.
  EXPECT_LT(std::abs(at(300.0)[control::kChRollEkfErr]), 0.01);
  EXPECT_LT(std::abs(at(300.0)[control::kChPitchEkfErr]), 0.01);
  // Yaw more slowly (observed only through the roll/yaw coupling), < 0.05° after 1 h.
  EXPECT_GT(std::abs(at(300.0)[control::kChYawEkfErr]), std::abs(at(300.0)[control::kChRollEkfErr]));
  for (double t = 3600.0; t <= 7200.0; t += 60.0) {
    ASSERT_LT(std::abs(at(t)[control::kChYawEkfErr]), 0.05) << "t = " << t;
  }
  // The filter's own 1-σ agrees with its error (consistency): |error| < 3σ after 1 h.
  for (double t = 3600.0; t <= 7200.0; t += 600.0) {
    EXPECT_LT(std::abs(at(t)[control::kChYawEkfErr]), 3.0 * at(t)[control::kChYawSigma] + 1e-4) << "t = " << t;
  }
}

TEST(PaperFigures, Eq32AsPrintedParksTheYawOffItsReference) {
  // The torquer logic exactly as printed: measured, not asserted as good. Held on, the
  // body-fixed torque is constant in the rotating orbit frame; the momentum circles a point
  // T_x/(h ω0) ≈ 0.23° off in yaw and the error stops changing sign.
  const ClosedLoopRun run("paper_fig9_eq32", kFourDays);
  const auto yaw = run.Last24h(control::kChYawErr);
  const auto& sc = run.session.scenario().spacecraft;
  const double tx = sc.torquer_dipole_Am2 * std::cos(sc.torquer_skew_rad) * run.session.scenario().environment.field_Bz_T;
  const double offset_deg = tx / (sc.h_nominal_Nms * 7.292115e-5) * 180.0 / M_PI;
  EXPECT_NEAR(std::abs(yaw.mean), offset_deg, 0.05);
  EXPECT_GT(run.Last24h(control::kChTorquer).mean * run.Last24h(control::kChTorquer).mean, 0.8)
      << "the torquer is stuck on one polarity";
}

}  // namespace
}  // namespace tiltops::scripting
