// control.pitch.profile (issue 10): the onboard pitch reference between 20-s ground updates,
// held as uplinked ("step", the paper's) or advanced at the uplinked rate ("ramp").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/actuators.hpp"
#include "sim/dynamics.hpp"
#include "sim/simulator.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;

sim::Scenario Fig9(const std::string& profile) {
  return LoadScenarioString("return { extends = 'paper_fig9', control = { pitch = { profile = '" + profile + "' } } }",
                            "fig9_" + profile + ".lua");
}

TEST(PitchProfile, StepIsTheDefaultAndRampIsReadFromTheScenario) {
  EXPECT_EQ(LoadScenarioFile(ResolveScenarioPath("paper_fig9")).control.pitch.profile, sim::PitchProfile::kStep);
  EXPECT_EQ(Fig9("step").control.pitch.profile, sim::PitchProfile::kStep);
  EXPECT_EQ(Fig9("ramp").control.pitch.profile, sim::PitchProfile::kRamp);
  EXPECT_TRUE(sim::MakeRigidBodyModel(Fig9("ramp")).pitch_ramp);
  EXPECT_FALSE(sim::MakeRigidBodyModel(Fig9("step")).pitch_ramp);
}

TEST(PitchProfile, AnUnknownProfileIsNamedWithItsPlaceAndTheNearestChoice) {
  try {
    Fig9("rmap");
    FAIL() << "loaded";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("fig9_rmap.lua: control.pitch.profile must be one of \"step\", \"ramp\", "
                                    "got \"rmap\"; did you mean \"ramp\"?"));
  }
}

TEST(PitchProfile, TheRampIsTheUplinkedReferenceAdvancedAtItsRate) {
  sim::ActuatorTimeline timeline;
  timeline.SetPitchReference(100.0, 1e-3, 2e-8);
  timeline.SetPitchReference(120.0, 1.0004e-3, 2.1e-8);
  const sim::PiecewiseInputs u = timeline.At(110.0);
  EXPECT_EQ(u.pitch_ref_t_s, 100.0);
  sim::RigidBodyModel m;
  // The step profile applies the uplinked value unchanged (the paper's zero-order hold).
  EXPECT_EQ(sim::OnboardInputs(m, u, 110.0).pitch_ref, 1e-3);
  m.pitch_ramp = true;
  EXPECT_DOUBLE_EQ(sim::OnboardInputs(m, u, 110.0).pitch_ref, 1e-3 + 2e-8 * 10.0);
  EXPECT_EQ(sim::OnboardInputs(m, u, 110.0).pitch_ref_rate, 2e-8);
  // Just before the next update the ramp has nearly reached it: the step the loop sees is
  // the reference's curvature over 20 s, not its slope.
  const double before = sim::OnboardInputs(m, timeline.At(119.999), 119.999).pitch_ref;
  const double after = sim::OnboardInputs(m, timeline.At(120.0), 120.0).pitch_ref;
  EXPECT_NEAR(after - before, 1.0004e-3 - (1e-3 + 2e-8 * 19.999), 1e-15);
  EXPECT_LT(std::abs(after - before), std::abs(1.0004e-3 - 1e-3));
}

struct SixHours {
  explicit SixHours(const std::string& profile) : session(Fig9(profile)) {
    const control::AdvanceResult r = session.AdvanceTo(6 * 3600.0);
    EXPECT_TRUE(r.ok()) << r.message;
  }
  control::Session session;
};

TEST(PitchProfile, TheRampSparesTheSolverTheTwentySecondStepsAndTracksAsWell) {
  const SixHours step("step"), ramp("ramp");
  const sim::IntegratorStats s = step.session.truth().stats(), r = ramp.session.truth().stats();
  std::printf("6 h of Fig. 9: step %ld steps %ld rhs %ld error-test failures; ramp %ld / %ld / %ld\n", s.steps,
              s.rhs_evals, s.error_test_failures, r.steps, r.rhs_evals, r.error_test_failures);
  // Most error-test failures of the step profile follow the 20-s updates (issue 10: 81 %).
  EXPECT_LT(static_cast<double>(r.error_test_failures), 0.3 * static_cast<double>(s.error_test_failures));
  EXPECT_LT(static_cast<double>(r.rhs_evals), 0.7 * static_cast<double>(s.rhs_evals));
  EXPECT_LT(r.steps, s.steps);
  // The pitch error is what the loop makes of it either way: within 2 % (RMS, last 3 h).
  const double rms_step = step.session.history().Stats(control::kChPitchErr, 3 * 3600.0).rms;
  const double rms_ramp = ramp.session.history().Stats(control::kChPitchErr, 3 * 3600.0).rms;
  std::printf("pitch error rms over the last 3 h: step %.7f deg, ramp %.7f deg\n", rms_step, rms_ramp);
  EXPECT_NEAR(rms_ramp / rms_step, 1.0, 0.02);
  // The filter replays the same onboard law: what the operator sees (estimate − reference)
  // is as good.
  const double est_step = step.session.history().Stats(control::kChPitchEstErr, 3 * 3600.0).rms;
  const double est_ramp = ramp.session.history().Stats(control::kChPitchEstErr, 3 * 3600.0).rms;
  EXPECT_NEAR(est_ramp / est_step, 1.0, 0.05);
}

}  // namespace
}  // namespace tiltops::scripting
