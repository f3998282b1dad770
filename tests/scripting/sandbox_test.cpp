// scripting/sandbox: the libraries a sandbox opens, strict globals, text-only load, the one
// limit hook (instructions, wall time, memory; across coroutines and past pcall), and the
// pattern-cost bound, on a bare Lua state.
#include "scripting/sandbox.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "scripting/lua_util.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

int Undefined(lua_State* L) {
  lua_pushfstring(L, "undefined global '%s'", lua_tostring(L, 2));
  return 1;
}

// Runs source in a sandbox with strict globals and the given limits; returns "" or the error.
std::string RunSandboxed(const std::string& source, RunLimits* limits, std::size_t memory = 0) {
  LuaStatePtr state = NewLuaState(memory);
  lua_State* L = state.get();
  OpenSandboxLibs(L);
  lua_pushglobaltable(L);
  MakeStrictGlobals(L, -1, Undefined, "globals");
  if (LoadText(L, source, "=test") != LUA_OK) return ToMessage(L, -1);
  PushStrictEnv(L, -2, /*guard_globals=*/true);  // stack: [_G, chunk, env]
  lua_setupvalue(L, -2, 1);
  if (limits != nullptr) ArmLimits(L, limits);
  const int status = ProtectedCall(L, 0, 0);
  DisarmLimits(L);
  return status == LUA_OK ? std::string() : ToMessage(L, -1);
}

TEST(SandboxLib, OpensOnlyTheSafeLibraries) {
  EXPECT_EQ(RunSandboxed("assert(string and table and math and utf8 and coroutine)", nullptr), "");
  for (const char* name : {"io", "os", "package", "debug", "dofile", "loadfile"}) {
    EXPECT_THAT(RunSandboxed(std::string("local x = ") + name, nullptr), HasSubstr(std::string("undefined global '") + name));
  }
}

TEST(SandboxLib, LoadAcceptsTextOnly) {
  EXPECT_EQ(RunSandboxed("assert(load('return 1')() == 1)", nullptr), "");
  // Bytecode (a chunk starting with ESC) is refused, whatever mode is asked for.
  EXPECT_EQ(RunSandboxed("local f, err = load('\\27Lua', 'x', 'b') assert(f == nil and err:find('binary chunk', 1, true))", nullptr), "");
}

TEST(SandboxLib, StrictGlobalsNameTheLineAndGuardAssignments) {
  EXPECT_THAT(RunSandboxed("local x = undefined_name", nullptr), StartsWith("test:1: undefined global 'undefined_name'"));
  EXPECT_THAT(RunSandboxed("string = 1", nullptr), HasSubstr("cannot assign to 'string'"));
  EXPECT_EQ(RunSandboxed("mine = 1 assert(mine == 1)", nullptr), "");  // own globals are fine
}

TEST(SandboxLib, InstructionLimitCannotBeCaughtByPcall) {
  RunLimits limits;
  limits.max_instructions = 100'000;
  limits.what = "the test";
  EXPECT_THAT(RunSandboxed("while true do pcall(function() while true do end end) end", &limits),
              HasSubstr("test:1: the test exceeded 100000 Lua instructions (an endless loop?)"));
}

TEST(SandboxLib, WallTimeStopsLoopsOfShortCoroutinesThatTheCountMisses) {
  // Each fresh coroutine starts its own hook count, so one that runs fewer instructions than
  // a hook period never reaches the hook; the loop around it is caught by wall time.
  RunLimits limits;
  limits.max_instructions = 50'000'000;
  limits.max_wall_s = 0.5;
  limits.what = "the test";
  const auto start = std::chrono::steady_clock::now();
  const std::string err = RunSandboxed(
      "while true do pcall(coroutine.wrap(function() for i = 1, 300 do end end)) end", &limits);
  EXPECT_THAT(err, HasSubstr("ran for more than 0.5 s of wall time"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(SandboxLib, RefusedMemoryStopsAPcallLoop) {
  RunLimits limits;
  limits.max_instructions = 50'000'000;
  limits.memory_is_fatal = true;
  limits.memory_limit_bytes = std::size_t{32} << 20;
  limits.what = "the test";
  const auto start = std::chrono::steady_clock::now();
  const std::string err = RunSandboxed(
      "while true do pcall(function() local t = {} while true do t[#t + 1] = string.rep('x', 1 << 20) end end) end",
      &limits, limits.memory_limit_bytes);
  EXPECT_THAT(err, HasSubstr("exceeded its memory limit of 32 MiB"));
  // It ends (an endless loop would meet CTest's timeout instead); the bound is generous so
  // that a loaded machine does not fail it: this is not a speed test.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
}

TEST(PatternCost, CountsStartsAndQuantifierChoices) {
  EXPECT_EQ(PatternCost("abc", "^abc"), 1.0);
  EXPECT_EQ(PatternCost("abc", "abc"), 4.0);            // four starts
  EXPECT_EQ(PatternCost("abc", "^a?b"), 2.0);           // '?': two choices
  EXPECT_EQ(PatternCost("abc", "^.*"), 4.0);            // '*': #s + 1 choices
  EXPECT_EQ(PatternCost("abc", "^%a+[%d%%]-"), 16.0);   // classes and sets are single items
  EXPECT_EQ(PatternCost("abc", "^%*"), 1.0);            // an escaped '*' is a literal
  EXPECT_GT(PatternCost(std::string(40, 'a'), std::string(80, '?')), kMaxPatternCost);
}

TEST(SandboxLib, CostlyPatternsAreRefusedPlainFindsAllowed) {
  const std::string setup = "local s = string.rep('a', 40) local p = string.rep('a?', 40) .. s\n";
  EXPECT_THAT(RunSandboxed(setup + "string.find(s, p)", nullptr), HasSubstr("string.find: pattern too costly"));
  EXPECT_THAT(RunSandboxed(setup + "s:match(p)", nullptr), HasSubstr("string.match: pattern too costly"));
  EXPECT_EQ(RunSandboxed(setup + "assert(string.find(s, p, 1, true) == nil)", nullptr), "");
  EXPECT_EQ(RunSandboxed("assert(('key=value'):match('^(%w+)=(%w+)$') == 'key')", nullptr), "");
}

}  // namespace
}  // namespace tiltops::scripting
