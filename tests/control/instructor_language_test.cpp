// The instructor's `fault` lines (control/instructor_language.cpp) and the operator
// language's refusal of them.
#include "control/instructor_language.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "control/operator_language.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

std::string ErrorOf(const std::string& line) {
  try {
    ParseFaultLine(line, 100.0);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument for " << line;
  return "";
}

TEST(InstructorLanguage, KindsWithBlanksOrUnderscoresAndTheirParameters) {
  sim::FaultSpec f = ParseFaultLine("fault earth_sensor bias roll 0.1", 100.0);
  EXPECT_EQ(f.kind, sim::FaultKind::kEarthSensorBias);
  EXPECT_EQ(f.axis, sim::FaultAxis::kRoll);
  EXPECT_DOUBLE_EQ(f.value, rad(0.1));
  EXPECT_EQ(f.at_s, 100.0);
  EXPECT_TRUE(f.open_ended());
  f = ParseFaultLine("fault pivot stuck for 2h", 100.0);
  EXPECT_EQ(f.kind, sim::FaultKind::kPivotStuck);
  EXPECT_EQ(f.duration_s, 7200.0);
  f = ParseFaultLine("fault torquer_stuck_on at +00:30:00", 100.0);
  EXPECT_EQ(f.kind, sim::FaultKind::kTorquerStuckOn);
  EXPECT_EQ(f.at_s, 1900.0);
  f = ParseFaultLine("fault uplink delay 45s at 2h for 10m", 100.0);
  EXPECT_EQ(f.value, 45.0);
  EXPECT_EQ(f.at_s, 7200.0);
  EXPECT_EQ(f.duration_s, 600.0);
  f = ParseFaultLine("fault sensor intrusion moon", 0.0);
  EXPECT_EQ(f.body, sim::FaultBody::kMoon);
  EXPECT_DOUBLE_EQ(f.value, rad(sim::kMoonIntrusionPeak_deg));
  f = ParseFaultLine("fault sensor intrusion sun 0.5 for 1d", 0.0);
  EXPECT_DOUBLE_EQ(f.value, rad(0.5));
  EXPECT_EQ(ParseFaultLine("fault geomagnetic disturbance 3", 0.0).value, 3.0);
  EXPECT_DOUBLE_EQ(ParseFaultLine("fault pivot drift -0.001", 0.0).value, rad(-0.001));
  EXPECT_EQ(ParseFaultLine("fault wheel torque degradation 0.3", 0.0).kind, sim::FaultKind::kWheelTorqueDegradation);
}

TEST(InstructorLanguage, BadLinesSayWhatIsWrong) {
  EXPECT_NE(ErrorOf("fault pivot wobble").find("unknown kind"), std::string::npos);
  EXPECT_NE(ErrorOf("fault earth_sensor bias yaw 0.1").find("axis must be roll or pitch"), std::string::npos);
  EXPECT_NE(ErrorOf("fault earth_sensor bias roll").find("the bias in deg is missing"), std::string::npos);
  EXPECT_NE(ErrorOf("fault earth_sensor noise x").find("the factor must be a number in [-1000000, 1000000], got \"x\": not a number"), std::string::npos);
  EXPECT_NE(ErrorOf("fault wheel torque degradation 2").find("factor must be in [0, 1]"), std::string::npos);
  EXPECT_NE(ErrorOf("fault pivot stuck for -2h").find("negative"), std::string::npos);
  EXPECT_NE(ErrorOf("fault pivot stuck at 10").find("in the past"), std::string::npos);
  EXPECT_NE(ErrorOf("fault pivot stuck now").find("unexpected 'now'"), std::string::npos);
}

TEST(InstructorLanguage, OperatorsAreRefused) {
  EXPECT_THROW(ValidateOperatorLine("fault pivot stuck"), std::invalid_argument);
  Session s(testing::KoreasatScenario());
  const OperatorResult r = ExecuteOperatorLine(s, "fault pivot stuck", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("instructor"), std::string::npos) << r.message;
  EXPECT_TRUE(s.faults().empty());
}

TEST(InstructorLanguage, InjectClearList) {
  Session s(testing::KoreasatScenario());
  ASSERT_TRUE(s.AdvanceTo(60.0).ok());
  OperatorResult r = ExecuteInstructorLine(s, "fault pivot stuck for 2h");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.message, "fault #1 pivot_stuck from 00:01:00 to 02:01:00");
  r = ExecuteInstructorLine(s, "fault list");
  EXPECT_NE(r.message.find("#1 pivot_stuck  00:01:00 to 02:01:00  ACTIVE (instructor)"), std::string::npos) << r.message;
  EXPECT_TRUE(ExecuteInstructorLine(s, "fault clear 1").ok);
  EXPECT_FALSE(ExecuteInstructorLine(s, "fault clear 1").ok);
  EXPECT_FALSE(ExecuteInstructorLine(s, "fault clear x").ok);
  EXPECT_TRUE(s.faults()[0].cleared);
  EXPECT_NE(InstructorLanguageHelp().find("geomagnetic_disturbance"), std::string::npos);
}

}  // namespace
}  // namespace tiltops::control
