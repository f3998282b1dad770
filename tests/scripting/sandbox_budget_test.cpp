// scripting/sandbox, issue 26: every way Lua code runs is under the one budget. The main
// chunk, coroutines, metamethods, xpcall message handlers, an error object's __tostring
// (called when the error is formatted), comparators and gsub callbacks all stop at the
// instruction and wall limits; no finalizer can be set (Lua runs them with hooks off and at
// lua_close); a signal stops any of them within a hook period; rawset cannot change a
// read-only table; data files (scenarios, campaigns) run under the same hook.
#include "scripting/sandbox.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "scripting/lua_util.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/signal_guard.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

int Undefined(lua_State* L) {
  lua_pushfstring(L, "undefined global '%s'", lua_tostring(L, 2));
  return 1;
}

// Runs source in a sandbox under limits (closing the state is part of the run); returns ""
// or the error message, and how long it all took in *seconds.
std::string RunBudgeted(const std::string& source, RunLimits& limits, double* seconds = nullptr) {
  const auto start = Clock::now();
  std::string result;
  {
    LuaStatePtr state = NewLuaState(std::size_t{64} << 20);
    lua_State* L = state.get();
    OpenSandboxLibs(L);
    lua_pushglobaltable(L);
    MakeStrictGlobals(L, -1, Undefined, "globals");
    if (LoadText(L, source, "=test") != LUA_OK) return ToMessage(L, -1);
    PushStrictEnv(L, -2, /*guard_globals=*/false);  // stack: [_G, chunk, env]
    lua_setupvalue(L, -2, 1);
    ArmLimits(L, &limits);
    const int status = ProtectedCall(L, 0, 0);
    DisarmLimits(L);
    result = status == LUA_OK ? std::string() : ToMessage(L, -1);
  }  // lua_close: would run every pending finalizer
  if (seconds != nullptr) *seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

RunLimits TestLimits(long long instructions = 1'000'000, double wall_s = 2.0) {
  RunLimits limits;
  limits.max_instructions = instructions;
  limits.max_wall_s = wall_s;
  limits.what = "the test";
  return limits;
}

// Code that never ends, entered by every route Lua code can run by.
const std::vector<std::pair<const char*, const char*>>& EndlessRoutes() {
  static const std::vector<std::pair<const char*, const char*>> routes = {
      {"main chunk", "while true do end"},
      {"coroutine", "coroutine.wrap(function() while true do end end)()"},
      {"nested coroutines", "coroutine.wrap(function() coroutine.wrap(function() while true do end end)() end)()"},
      {"__index", "local t = setmetatable({}, {__index = function() while true do end end}) local x = t.a"},
      {"__newindex", "local t = setmetatable({}, {__newindex = function() while true do end end}) t.a = 1"},
      {"__add", "local t = setmetatable({}, {__add = function() while true do end end}) local x = t + 1"},
      {"__eq", "local m = {__eq = function() while true do end end} local x = setmetatable({}, m) == setmetatable({}, m)"},
      {"__lt", "local m = {__lt = function() while true do end end} local x = setmetatable({}, m) < setmetatable({}, m)"},
      {"__concat", "local t = setmetatable({}, {__concat = function() while true do end end}) local x = t .. 'a'"},
      {"__call", "local t = setmetatable({}, {__call = function() while true do end end}) t()"},
      {"__len", "local t = setmetatable({}, {__len = function() while true do end end}) local x = #t"},
      {"__close", "do local x <close> = setmetatable({}, {__close = function() while true do end end}) end"},
      {"__tostring via tostring", "tostring(setmetatable({}, {__tostring = function() while true do end end}))"},
      {"xpcall handler", "xpcall(function() error('x') end, function() while true do end end)"},
      {"xpcall handler that raises again", "xpcall(function() error('x') end, function(m) while true do end error(m) end)"},
      {"pcall in a loop", "while true do pcall(function() while true do end end) end"},
      {"error object __tostring",
       "error(setmetatable({}, {__tostring = function() while true do end end}))"},
      {"table.sort comparator", "table.sort({3, 2, 1}, function() while true do end end)"},
      {"gsub callback", "string.gsub('abc', '.', function() while true do end end)"},
      {"load()ed chunk", "load('while true do end')()"},
      {"string.rep churn (wall time)", "while true do local s = string.rep('x', 1 << 16) end"},
  };
  return routes;
}

TEST(SandboxBudget, EveryRouteIntoLuaStopsAtTheInstructionOrWallLimit) {
  for (const auto& [route, source] : EndlessRoutes()) {
    RunLimits limits = TestLimits();
    double seconds = 0.0;
    const std::string err = RunBudgeted(source, limits, &seconds);
    EXPECT_THAT(err, ::testing::AnyOf(HasSubstr("exceeded 1000000 Lua instructions"),
                                      HasSubstr("ran for more than 2 s of wall time"),
                                      HasSubstr("error in error handling"), HasSubstr("C stack overflow")))
        << route;
    EXPECT_TRUE(limits.exceeded) << route;
    EXPECT_LT(seconds, 6.0) << route;
  }
}

TEST(SandboxBudget, FinalizersCannotBeSet) {
  for (const char* source : {"setmetatable({}, {__gc = function() while true do end end})",
                             "setmetatable({}, {__gc = false})",
                             "setmetatable({}, {__gc = setmetatable({}, {__call = function() end})})",
                             "local mt = {__gc = print} setmetatable({}, mt)"}) {
    RunLimits limits = TestLimits();
    EXPECT_THAT(RunBudgeted(source, limits), HasSubstr("test:1: setmetatable: __gc finalizers are not allowed")) << source;
  }
  // Lua marks a table for finalization in setmetatable: a __gc added to the metatable later is
  // never called, not even when the state closes.
  RunLimits limits = TestLimits();
  double seconds = 0.0;
  EXPECT_EQ(RunBudgeted("local mt = {} keep = setmetatable({}, mt) for i = 1, 1000 do setmetatable({}, mt) end\n"
                        "mt.__gc = function() while true do end end\n"
                        "for i = 1, 100000 do local t = {i} end",
                        limits, &seconds),
            "");
  // ... and from then on that metatable is refused.
  EXPECT_THAT(RunBudgeted("local mt = {} mt.__gc = nil setmetatable({}, mt) mt.__gc = print setmetatable({}, mt)", limits),
              HasSubstr("__gc finalizers are not allowed"));
  EXPECT_LT(seconds, 2.0);
  // Metatables without __gc are fine.
  EXPECT_EQ(RunBudgeted("assert(getmetatable(setmetatable({}, {__index = {a = 1}})).__index.a == 1)", limits), "");
}

// Sends `sig` to this process after `delay`, from another thread.
std::thread SignalLater(int sig, std::chrono::milliseconds delay) {
  return std::thread([sig, delay] {
    std::this_thread::sleep_for(delay);
    kill(getpid(), sig);
  });
}

TEST(SandboxBudget, ASignalStopsLuaOnEveryRouteWithinAHookPeriod) {
  for (const auto& [route, source] : EndlessRoutes()) {
    const SignalGuard guard;
    RunLimits limits = TestLimits(0, 0.0);  // no instruction or wall limit: only the signal ends it
    std::thread sender = SignalLater(SIGTERM, std::chrono::milliseconds(100));
    double seconds = 0.0;
    const std::string err = RunBudgeted(source, limits, &seconds);
    sender.join();
    EXPECT_THAT(err, ::testing::AnyOf(HasSubstr("the test was interrupted by SIGTERM"),
                                      HasSubstr("error in error handling"), HasSubstr("C stack overflow")))
        << route;
    EXPECT_EQ(limits.interrupted, SIGTERM) << route;
    EXPECT_LT(seconds, 1.1) << route;
  }
}

TEST(SandboxBudget, RawsetCannotChangeARegisteredTable) {
  LuaStatePtr state = NewLuaState();
  lua_State* L = state.get();
  OpenSandboxLibs(L);
  lua_newtable(L);
  RegisterReadOnly(L, -1);
  lua_setglobal(L, "ro");
  EXPECT_TRUE(lua_getglobal(L, "ro") == LUA_TTABLE && IsReadOnly(L, -1));
  lua_pop(L, 1);
  const char* source =
      "local ok, err = pcall(rawset, ro, 'x', 1)\n"
      "assert(not ok and err:find('read-only', 1, true) and rawget(ro, 'x') == nil, err)\n"
      "local t = {} rawset(t, 'x', 1) assert(t.x == 1)\n";
  ASSERT_EQ(LoadText(L, source, "=test"), LUA_OK);
  EXPECT_EQ(ProtectedCall(L, 0, 0), LUA_OK) << ToMessage(L, -1);
}

// --- data files: scenarios and campaigns run under the same hook

TEST(SandboxBudget, ScenarioFilesRunUnderTheBudget) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"while true do end return {}", "exceeded 10000000 Lua instructions"},
      {"xpcall(error, function() while true do end end) return {}", "exceeded 10000000 Lua instructions"},
      {"error(setmetatable({}, {__tostring = function() while true do end end}))", "exceeded 10000000 Lua instructions"},
      {"setmetatable({}, {__gc = function() while true do end end}) return {}", "__gc finalizers are not allowed"},
      {"while true do local s = string.rep('x', 1 << 16) end", "ran for more than 10 s of wall time"},
  };
  for (const auto& [source, expected] : cases) {
    const auto start = Clock::now();
    try {
      LoadScenarioString(source, "hostile.lua");
      ADD_FAILURE() << "accepted: " << source;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(expected)) << source;
      EXPECT_THAT(e.what(), HasSubstr("hostile.lua:1:")) << source;
    }
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 13.0) << source;
  }
}

TEST(SandboxBudget, ASignalInterruptsAScenarioFile) {
  {
    const SignalGuard guard;
    std::thread sender = SignalLater(SIGINT, std::chrono::milliseconds(100));
    const auto start = Clock::now();
    try {
      LoadScenarioString("while true do local s = string.rep('x', 100) end", "slow.lua");
      ADD_FAILURE() << "no exception";
    } catch (const Interrupted& e) {
      EXPECT_EQ(e.signal(), SIGINT);
      EXPECT_THAT(e.what(), HasSubstr("slow.lua: interrupted by SIGINT"));
    }
    sender.join();
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.1);
  }
}

}  // namespace
}  // namespace tiltops::scripting
