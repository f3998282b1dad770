// scripting/procedure_engine, issue 26: a procedure (its body, its coroutines, metamethods,
// xpcall handlers, error objects, watchdogs, wait_for conditions, required libraries) runs
// under one budget per simulated instant; waits below a frame take a frame; what it can
// create (commands, events, files) is bounded with an error naming the limit; the API tables
// cannot be changed by rawset or through the string metatable; a signal aborts it at once.
#include "scripting/procedure_engine.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "control/session.hpp"
#include "scripting/procedure_api.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/signal_guard.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-budget-test");
  fs::create_directories(dir / "lib");
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::unique_ptr<control::Session> NewSession() {
  return std::make_unique<control::Session>(LoadScenarioFile(DefaultScenarioPath()));
}

EngineOptions SmallBudget() {
  EngineOptions o;
  o.instruction_limit = 1'000'000;
  o.wall_limit_s = 2.0;
  o.lib_dir = (Dir() / "lib").string();
  o.out_dir = Dir().string();
  return o;
}

struct Outcome {
  ProcedureState state;
  std::string error;
  double seconds;
  double sim_t;
};

// Runs the procedure text for up to `sim_s` simulated seconds.
Outcome RunProcedure(const std::string& name, const std::string& text, double sim_s = 600.0,
                     EngineOptions o = SmallBudget()) {
  auto s = NewSession();
  ProcedureEngine e(*s, o);
  const auto start = Clock::now();
  s->AdvanceTo(0.0);
  e.Start(WriteFile(name, text));
  s->AdvanceTo(sim_s);
  return {e.state(), e.error(), std::chrono::duration<double>(Clock::now() - start).count(), s->time()};
}

TEST(ProcedureBudget, EveryRouteIntoLuaIsStopped) {
  WriteFile("lib/spin.lua", "while true do end\n");
  WriteFile("lib/gc.lua", "setmetatable({}, {__gc = function() while true do end end})\nreturn {}\n");
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"body", "while true do end"},
      {"coroutine", "coroutine.wrap(function() while true do end end)()"},
      {"metamethod", "local t = setmetatable({}, {__index = function() while true do end end}) local x = t.a"},
      {"xpcall handler", "xpcall(function() error('x') end, function() while true do end end)"},
      {"pcall loop", "while true do pcall(function() while true do end end) end"},
      {"error object __tostring", "error(setmetatable({}, {__tostring = function() while true do end end}))"},
      {"watchdog", "watchdog(function() while true do end end) wait(60)"},
      {"wait_for condition", "wait_for(function() if now() > 5 then while true do end end end, 600)"},
      {"require", "require('spin')"},
      {"wait(0) loop sharing one instant's budget", "while true do for i = 1, 200000 do end wait(0) end"},
      {"wall time of few instructions", "while true do local s = string.rep('x', 1 << 16) end"},
  };
  for (const auto& [route, body] : routes) {
    const Outcome r = RunProcedure("route.lua", body + "\n");
    EXPECT_EQ(r.state, ProcedureState::kFailed) << route;
    EXPECT_THAT(r.error, ::testing::AnyOf(HasSubstr("exceeded 1000000 Lua instructions"),
                                          HasSubstr("ran for more than 2 s of wall time"),
                                          HasSubstr("__tostring failed")))
        << route;
    EXPECT_LT(r.seconds, 8.0) << route;
  }
  for (const char* gc : {"setmetatable({}, {__gc = function() while true do end end})", "require('gc')"}) {
    const Outcome r = RunProcedure("gc.lua", std::string(gc) + "\nwait(10)\n");
    EXPECT_EQ(r.state, ProcedureState::kFailed) << gc;
    EXPECT_THAT(r.error, HasSubstr("__gc finalizers are not allowed")) << gc;
  }
}

TEST(ProcedureBudget, WaitsBelowAFrameTakeAFrame) {
  // The default scenario's frame is 2 s: a wait, a wait_until or a timeout below it takes it.
  Outcome r = RunProcedure("tiny_waits.lua",
                           "local t0 = now()\n"
                           "for i = 1, 100 do wait(1e-9) end\n"
                           "check(now() - t0 == 200, 'a hundred wait(1e-9) take a hundred frames: %.9g', now() - t0)\n"
                           "t0 = now() wait(1e-300) check(now() - t0 == 2, 'wait(1e-300) takes a frame')\n"
                           "t0 = now() wait(0.5) check(now() - t0 == 2, 'wait(0.5) takes a frame')\n"
                           "t0 = now() wait_until(now() + 1e-6) check(now() - t0 == 2, 'wait_until just ahead takes a frame')\n"
                           "t0 = now() wait_for(function() return false end, 1e-9) check(now() - t0 == 2, 'a tiny timeout takes a frame')\n"
                           "t0 = now() wait(0) check(now() == t0, 'wait(0) stays at the instant')\n"
                           "t0 = now() wait(5.5) check(now() - t0 == 5.5, 'a wait above a frame is exact')\n"
                           "for _, bad in ipairs({-1, 0/0, math.huge, -math.huge}) do\n"
                           "  local ok, err = pcall(wait, bad)\n"
                           "  check(not ok and err:find('finite and >= 0', 1, true), 'wait(%s) is refused', tostring(bad))\n"
                           "end\n"
                           "local ok = pcall(wait_for, function() return false end, 0/0)\n"
                           "check(not ok, 'wait_for with a nan timeout is refused')\n"
                           "ok = pcall(wait_until, 0/0)\n"
                           "check(not ok, 'wait_until(nan) is refused')\n"
                           "require_that(true, 'done')\n",
                           1000.0);
  EXPECT_EQ(r.state, ProcedureState::kFinished) << r.error;
  auto s = NewSession();
  ProcedureEngine e(*s, SmallBudget());
  s->AdvanceTo(0.0);
  e.Start(WriteFile("spin_wait.lua", "while true do wait(1e-12) end\n"));
  const auto start = Clock::now();
  s->AdvanceTo(200.0);  // one resume per frame, not 10^12 per frame
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0);
  EXPECT_TRUE(e.active());
  EXPECT_EQ(s->failed_checks(), 0);
}

TEST(ProcedureBudget, CreationIsBoundedWithTheLimitNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"for i = 1, 1e6 do schedule.at(3600 + i, 'pivot_step', {deg = 0.001}) end", "commands pending, at most 1000 at once"},
      {"for i = 1, 1e6 do cmd.pivot_step{deg = 0.001, at = 7200 + i} end", "commands pending, at most 1000 at once"},
      {"for i = 1, 1e6 do log('line %d', i) end", "at most 200000"},
      {"for i = 1, 1e6 do print(i) end", "at most 200000"},
      {"for i = 1, 1e6 do check(true, 'x') end", "at most 200000"},
      {"for i = 1, 1e6 do step('s' .. i, function() end) end", "steps of different names, at most 1000"},
      {"for i = 1, 1e6 do step('same', function() end) end", "at most 200000"},
      {"for i = 1, 1e6 do watchdog.stop(watchdog(function() end)) end", "at most 200000"},
      {"for i = 1, 1e4 do output.write('f' .. i .. '.txt', '') end", "files, at most 256"},
  };
  for (const auto& [body, expected] : cases) {
    EngineOptions o = SmallBudget();
    o.instruction_limit = 50'000'000;
    o.wall_limit_s = 30.0;
    const Outcome r = RunProcedure("create.lua", body + "\n", 10.0, o);
    EXPECT_EQ(r.state, ProcedureState::kFailed) << body;
    EXPECT_THAT(r.error, HasSubstr(expected)) << body;
    EXPECT_THAT(r.error, HasSubstr("the limit of one procedure run")) << body;
    EXPECT_LT(r.seconds, 20.0) << body;
  }
  // Within the limits all is well: a thousand commands spread over a day.
  const Outcome ok = RunProcedure("plan.lua", "for i = 1, 900 do schedule.at(3600 + 60 * i, 'pivot_step', {deg = 0.0001}) end\n", 10.0);
  EXPECT_EQ(ok.state, ProcedureState::kFinished) << ok.error;
}

// The totals grow with simulated time: a long daily plan names a few steps and writes a file
// a day (a year of it is ~1,100 step names and 365 files), a loop does it in one instant.
TEST(ProcedureBudget, CreationLimitsGrowWithSimulatedTime) {
  EXPECT_DOUBLE_EQ(kStepsPerRun.At(0.0), 1000.0);
  EXPECT_DOUBLE_EQ(kStepsPerRun.At(-5.0), 1000.0);
  EXPECT_DOUBLE_EQ(kStepsPerRun.At(10 * 86400.0), 2000.0);
  EXPECT_DOUBLE_EQ(kOutputFilesPerRun.At(365 * 86400.0), 256.0 + 3650.0);
  // A day in, 1,050 step names and 260 files are within the limits (1,100 and 266) ...
  const Outcome later = RunProcedure("later.lua",
                                     "wait(86400)\n"
                                     "for i = 1, 1050 do step('day ' .. i, function() end) end\n"
                                     "for i = 1, 260 do output.write('f' .. i .. '.txt', '') end\n",
                                     86400.0 + 10.0);
  EXPECT_EQ(later.state, ProcedureState::kFinished) << later.error;
  // ... and the limit's message says how it grew.
  const Outcome flood = RunProcedure("flood.lua", "wait(86400)\nfor i = 1, 1e6 do step('s' .. i, function() end) end\n",
                                     86400.0 + 10.0);
  EXPECT_EQ(flood.state, ProcedureState::kFailed);
  EXPECT_THAT(flood.error, HasSubstr("at most 1100 (1000 + 100 per simulated day)"));
}

TEST(ProcedureBudget, ApiTablesCannotBeChanged) {
  std::string names = "'string', 'table', 'math', 'utf8', 'coroutine', 'scenario'";
  for (const ApiTable& t : ApiTables()) names += std::string(", '") + t.name + "'";
  const std::string text =
      "for _, name in ipairs({" + names + "}) do\n"
      "  local t = _ENV[name]\n"
      "  local ok = pcall(rawset, t, 'format', print)\n"
      "  check(not ok and rawget(t, 'format') == nil, 'rawset(%s) is refused', name)\n"
      "  ok = pcall(function() t.injected = 1 end)\n"
      "  check(not ok, 'assigning into %s is refused', name)\n"
      "  ok = pcall(setmetatable, t, {})\n"
      "  check(not ok, 'setmetatable(%s) is refused', name)\n"
      "  check(type(getmetatable(t)) == 'string', 'the metatable of %s is hidden', name)\n"
      "  local f, s = pairs(t)\n"
      "  ok = pcall(function() s.injected = 1 end)\n"
      "  check(not ok and rawget(s, 'injected') == nil, 'pairs(%s) hands out no writable table', name)\n"
      "  for k, v in pairs(t) do check(t[k] == v, '%s.%s iterates', name, tostring(k)) break end\n"
      "end\n"
      "check(not pcall(function() getmetatable('').__index.format = print end), 'the string metatable is out of reach')\n"
      "check(not pcall(function() ('').format = print end), 'strings cannot be indexed for writing')\n"
      "check(('%d'):format(3) == '3', 'string methods still work')\n";
  auto s = NewSession();
  EngineOptions o = SmallBudget();
  o.instruction_limit = 50'000'000;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(WriteFile("readonly.lua", text));
  s->AdvanceTo(10.0);
  EXPECT_EQ(e.state(), ProcedureState::kFinished) << e.error();
  EXPECT_EQ(s->failed_checks(), 0);
  for (const control::CheckRecord& c : s->checks()) {
    EXPECT_TRUE(c.passed) << c.text;
  }
  // A second procedure of the same session sees the library unchanged.
  e.Start(WriteFile("after.lua", "require_that(string.format('%d', 4) == '4' and cmd.pivot_step ~= print, 'intact')\n"));
  s->AdvanceTo(20.0);
  EXPECT_EQ(e.state(), ProcedureState::kFinished) << e.error();
}

TEST(ProcedureBudget, ASignalAbortsTheProcedureAtOnce) {
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"body", "while true do local s = string.rep('x', 100) end"},
      {"xpcall handler", "xpcall(error, function() while true do end end)"},
      {"error object __tostring", "error(setmetatable({}, {__tostring = function() while true do end end}))"},
      {"coroutine", "coroutine.wrap(function() while true do end end)()"},
  };
  for (const auto& [route, body] : routes) {
    const SignalGuard guard;
    EngineOptions o = SmallBudget();
    o.instruction_limit = 2'000'000'000;
    o.wall_limit_s = 600.0;
    auto s = NewSession();
    ProcedureEngine e(*s, o);
    s->AdvanceTo(0.0);
    std::thread sender([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      kill(getpid(), SIGTERM);
    });
    const auto start = Clock::now();
    e.Start(WriteFile("signalled.lua", body + "\n"));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    sender.join();
    EXPECT_LT(seconds, 1.2) << route;
    EXPECT_EQ(e.state(), ProcedureState::kAborted) << route << ": " << e.error();
    EXPECT_THAT(e.error(), HasSubstr("interrupted by SIGTERM")) << route;
  }
}

}  // namespace
}  // namespace tiltops::scripting
