// control.pivot.mode and update_s in scenario files (scripting/scenario_schema_pivot.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& source) {
  try {
    LoadScenarioString(source, "pivot_mode.lua");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PivotMode, DefaultsToPairsAndReadsContinuous) {
  const sim::Scenario pairs = LoadScenarioString("return { extends = 'koreasat_i2' }", "pairs.lua");
  EXPECT_EQ(pairs.control.pivot.mode, sim::PivotMode::kPairs);
  const sim::Scenario cont = LoadScenarioString(
      "return { extends = 'koreasat_i2', control = { pivot = { mode = 'continuous', update_s = 120 } } }", "c.lua");
  EXPECT_EQ(cont.control.pivot.mode, sim::PivotMode::kContinuous);
  EXPECT_DOUBLE_EQ(cont.control.pivot.update_s, 120.0);
}

TEST(PivotMode, BadValuesAreRefusedNamingTheField) {
  EXPECT_THAT(ErrorOf("return { extends = 'koreasat_i2', control = { pivot = { mode = 'continous' } } }"),
              HasSubstr("control.pivot.mode must be one of \"pairs\", \"continuous\", got \"continous\"; did you "
                        "mean \"continuous\"?"));
  EXPECT_THAT(ErrorOf("return { extends = 'koreasat_i2', control = { pivot = { update_s = -5 } } }"),
              HasSubstr("control.pivot.update_s must be > 0, got -5"));
  EXPECT_THAT(ErrorOf("return { extends = 'koreasat_i2', control = { uplink_delay_s = 90, pivot = { mode = "
                      "'continuous', update_s = 60 } } }"),
              HasSubstr("control.pivot.update_s must be > control.uplink_delay_s = 90"));
  EXPECT_THAT(ErrorOf("return { extends = 'koreasat_i2', control = { pivot = { mode = 3 } } }"),
              HasSubstr("control.pivot.mode"));
}

}  // namespace
}  // namespace tiltops::scripting
