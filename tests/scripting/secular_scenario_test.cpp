// orbit.model in scenario files (issue 13): "two_body" by default, "secular" selectable,
// anything else refused naming the field and the choices.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {
namespace {

std::string ErrorOf(const std::string& source) {
  try {
    LoadScenarioString(source, "child.lua");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SecularScenario, TwoBodyIsTheDefaultAndSecularIsSelectable) {
  EXPECT_EQ(LoadScenarioFile(DefaultScenarioPath()).orbit.model, sim::OrbitModel::kTwoBody);
  const sim::Scenario s = LoadScenarioString("return { extends = 'koreasat_i2', orbit = { model = 'secular' } }", "child.lua");
  EXPECT_EQ(s.orbit.model, sim::OrbitModel::kSecular);
  EXPECT_EQ(s.orbit.elements.i_rad, LoadScenarioFile(DefaultScenarioPath()).orbit.elements.i_rad);
  const sim::Scenario shipped = LoadScenarioString("return { extends = 'koreasat_secular' }", "child.lua");
  EXPECT_EQ(shipped.orbit.model, sim::OrbitModel::kSecular);
  EXPECT_EQ(LoadScenarioString("return { extends = 'koreasat_i2', orbit = { model = 'two_body' } }", "child.lua").orbit.model,
            sim::OrbitModel::kTwoBody);
}

TEST(SecularScenario, AnOpmOrbitTakesTheModelToo) {
  const sim::Scenario s =
      LoadScenarioString("return { extends = 'koreasat_opm', orbit = { model = 'secular' } }", "child.lua");
  EXPECT_EQ(s.orbit.model, sim::OrbitModel::kSecular);
}

TEST(SecularScenario, AnUnknownModelIsRefusedWithTheChoices) {
  const std::string e = ErrorOf("return { extends = 'koreasat_i2', orbit = { model = 'secualr' } }");
  EXPECT_NE(e.find("orbit.model must be one of"), std::string::npos) << e;
  EXPECT_NE(e.find("\"secular\""), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean"), std::string::npos) << e;
  const std::string n = ErrorOf("return { extends = 'koreasat_i2', orbit = { model = 3 } }");
  EXPECT_NE(n.find("orbit.model"), std::string::npos) << n;
}

}  // namespace
}  // namespace tiltops::scripting
