// Facts about the numbers of operator and instructor lines (issue 26): every number of a
// line goes through util::ParseNumber, so nan, inf, 1e300, hex floats and trailing text are
// refused with the field and its range named, and change nothing; the bounds themselves
// and -0 parse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "control/instructor_language.hpp"
#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;

const std::vector<std::string> kHostile = {"nan", "inf", "-inf", "1e300", "-1e300", "0x1p3", "12abc", "1e400",
                                           "1e", "--1", "0.1.2", "1,5"};

struct Route {
  std::string before, after;  // the line is before + VALUE + after
  std::string field;          // what the message names
};

TEST(HostileNumbers, OperatorLinesRefuseThemOnEveryNumericRoute) {
  Session session(testing::KoreasatScenario());
  ASSERT_TRUE(session.AdvanceTo(10.0).ok());
  const std::vector<Route> routes = {
      {"pivot step ", "", "pivot step must be a number in [-180, 180] deg"},
      {"pitch bias ", "", "pitch bias must be a number in [-90, 90] deg"},
      {"pivot pair rate ", "", "rate must be a number in [-10, 10] deg/s"},
      {"pivot pair tau ", "", "tau must be a number in (0, 86400] s"},
      {"limit yaw_err red ", "", "limit value must be a number in [-1000000000, 1000000000]"},
      {"pivot step 0.1 at ", "", "duration"},
      {"insert +", " pivot step 0.1", "duration"},
  };
  for (const Route& r : routes) {
    for (const std::string& v : kHostile) {
      const std::size_t commands = session.queue().retained().size();
      const OperatorResult res = ExecuteOperatorLine(session, r.before + v + r.after, nullptr);
      EXPECT_FALSE(res.ok) << r.before << v;
      EXPECT_THAT(res.message, AnyOf(HasSubstr(r.field), HasSubstr(r.field == "duration" ? "negative time" : r.field)))
          << r.before << v;
      EXPECT_EQ(session.queue().retained().size(), commands) << r.before << v;
    }
  }
  // Just beyond a bound (one ulp written out) is refused, the bound itself is a number of the
  // line (the session then checks it against the spacecraft).
  EXPECT_THAT(ExecuteOperatorLine(session, "pivot step 180.00000000000003", nullptr).message,
              HasSubstr("pivot step must be a number in [-180, 180] deg"));
  EXPECT_THAT(ExecuteOperatorLine(session, "pivot step 180", nullptr).message, Not(HasSubstr("must be a number")));
  // -0: a number (zero), which the session refuses as a step of nothing.
  EXPECT_THAT(ExecuteOperatorLine(session, "pivot step -0", nullptr).message, Not(HasSubstr("must be a number")));
}

TEST(HostileNumbers, InstructorLinesRefuseThem) {
  for (const std::string& v : kHostile) {
    for (const std::string& line : {"fault earth_sensor bias roll " + v, "fault earth_sensor noise " + v,
                                    "fault pivot drift " + v, "fault pivot stuck at " + v,
                                    "fault pivot stuck for " + v, "fault uplink delay " + v}) {
      EXPECT_THROW(ParseFaultLine(line, 0.0), std::invalid_argument) << line;
    }
  }
  EXPECT_THROW(ParseFaultLine("fault pivot stuck for 3651d", 0.0), std::invalid_argument);
  EXPECT_NO_THROW(ParseFaultLine("fault pivot stuck for 3650d", 0.0));
}

}  // namespace
}  // namespace tiltops::control
