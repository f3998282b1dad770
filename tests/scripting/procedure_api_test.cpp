// scripting/procedure_api: what `tiltops check` knows of the API is read from the binding
// files' own tables, so every name it lists is really there at run time, and the names the
// prelude adds are found by running it.
#include "scripting/procedure_api.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "control/session.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::Contains;

TEST(ApiNames, GlobalsIncludeBindingsPreludeAndTables) {
  const auto& g = ApiGlobals();
  for (const char* name : {"now", "tlm", "truth", "wait_for", "step", "precondition", "wait_check", "pcall",
                           "coroutine", "cmd", "pivot", "scenario", "require"}) {
    EXPECT_THAT(g, Contains(std::string(name)));
  }
  EXPECT_TRUE(std::is_sorted(g.begin(), g.end()));
  EXPECT_EQ(std::adjacent_find(g.begin(), g.end()), g.end());  // no duplicates
}

TEST(ApiNames, EveryListedNameExistsAtRunTime) {
  // A procedure that reads every global and every table member check knows of.
  std::string src = "local n = 0\n";
  for (const std::string& name : ApiGlobals()) {
    src += "assert(" + name + " ~= nil, '" + name + "') n = n + 1\n";
  }
  for (const ApiTable& t : ApiTables()) {
    for (const std::string& m : t.members) {
      src += "assert(" + std::string(t.name) + "." + m + " ~= nil, '" + t.name + "." + m + "') n = n + 1\n";
    }
  }
  src += "log('api names present: %d', n)\n";
  const auto dir = tiltops::testing::ProcessScratch("tiltops-api-test");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "names.lua").string();
  std::ofstream(path) << src;
  control::Session s(LoadScenarioFile(DefaultScenarioPath()));
  EngineOptions o;
  o.instructor = true;
  ProcedureEngine e(s, o);
  s.AdvanceTo(0.0);
  e.Start(path);
  EXPECT_EQ(e.state(), ProcedureState::kFinished) << e.error();
  ASSERT_FALSE(ApiTables().empty());
}

TEST(ApiNames, CheckFindsAMemberBecauseTheTableHasIt) {
  const auto dir = tiltops::testing::ProcessScratch("tiltops-api-test");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "check.lua").string();
  std::ofstream(path) << "local p = pivot.predict{ t = 0 }\nlocal q = pivot.bogus()\n";
  const std::vector<std::string> problems = CheckProcedureFile(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], path + ":2: unknown pivot.bogus (pivot has ideal_deg, predict)");
}

}  // namespace
}  // namespace tiltops::scripting
