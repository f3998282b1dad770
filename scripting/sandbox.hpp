// The one Lua sandbox of tiltops, used by the scenario loader and the procedure engine:
//   - OpenSandboxLibs: linit.c's list minus io, os, package and debug (base, coroutine,
//     table, string, math, utf8); no dofile/loadfile; load() accepts source text only
//     (crafted bytecode can crash the VM); string matching refuses patterns whose
//     backtracking could run for minutes inside one C call (no hook can stop that);
//   - LoadText: luaL_loadbufferx(..., "t");
//   - MakeStrictGlobals, PushStrictEnv: an _ENV whose reads of undefined names raise
//     (Redis' strict globals);
//   - RunLimits + ArmLimits: the one count hook. It stops code that runs too many
//     instructions, too long in wall time, or (optionally) keeps running after the capped
//     allocator refused it memory; every coroutine the code creates counts into the same
//     budget (coroutines inherit the hook), and once tripped the hook fires at every
//     instruction so that a pcall cannot run the loop on. It also ends the run when the
//     process has received SIGINT/SIGTERM/SIGHUP (SignalGuard), so that a signal stops any Lua
//     code within a hook period;
//   - no finalizers: setmetatable refuses a metatable with __gc (Lua runs finalizers with
//     hooks off, so no limit could stop them);
//   - xpcall's message handler is skipped once the limits tripped (Lua calls it for the
//     hook's error with hooks still off);
//   - RegisterReadOnly: tables (API proxies) that the sandbox's rawset refuses to change.
// Lua errors longjmp through C++ frames: code between a Lua API call that can raise and the
// protected call that catches it must not own C++ objects with destructors.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

#include <lua.hpp>

namespace tiltops::scripting {

// Opens the sandbox's libraries into the global table. Call in protected mode or right
// after NewLuaState (memory errors here would reach the panic function).
void OpenSandboxLibs(lua_State* L);

// Loads source text only. chunkname as for luaL_loadbufferx ("@file.lua" makes messages
// read "file.lua:3: ..."). Returns the status; pushes the chunk or the error message.
int LoadText(lua_State* L, std::string_view source, const std::string& chunkname);

// Makes the table at globals_index strict: reading a name it does not have calls
// `undefined` (globals, key), which returns the message to raise ("undefined global 'x'")
// or nil (the name reads as nil). name: what getmetatable(globals) says.
void MakeStrictGlobals(lua_State* L, int globals_index, lua_CFunction undefined, const char* name);
// stack: [] -> [env]: a fresh _ENV over the (strict) globals at globals_index. With
// guard_globals, assigning to a name the globals have is an error (a procedure cannot
// replace an API function by a global of the same name).
void PushStrictEnv(lua_State* L, int globals_index, bool guard_globals);

// What one run of untrusted code (a scenario file, one resume of a procedure, one callback)
// may use. The messages read "<file:line: ><what> exceeded ...<suffix> (...)".
struct RunLimits {
  long long max_instructions = 0;  // 0: unlimited
  double max_wall_s = 0.0;         // 0: unlimited
  bool memory_is_fatal = false;    // a refused allocation stops the run even if pcall'd
  std::size_t memory_limit_bytes = 0;  // for the message only
  std::string what;                // "the scenario", "procedure"
  std::string suffix;              // " without waiting"
  std::string skip_chunk;          // frames of this chunk are not named (the API prelude)
  // Called once, with the message, when a limit trips (before the error is raised).
  void (*on_exceeded)(void* ctx, const std::string& message) = nullptr;
  void* ctx = nullptr;

  // --- the current run (ArmLimits resets these) ---
  long long used = 0;
  std::chrono::steady_clock::time_point started{};
  std::chrono::steady_clock::time_point paused{};  // PauseLimits: not counted until re-armed
  bool exceeded = false;
  int interrupted = 0;     // the signal that stopped the run, 0 if none
  char reason[160] = {0};  // "exceeded N Lua instructions", once exceeded
};

// How often the hook looks at the budget and the clock (instructions of one thread).
inline constexpr int kLimitHookChunk = 1'000;

// Resets the run and sets the count hook on `thread` (the thread about to run). The limits
// object must outlive the run; it is found through L's registry. reset = false continues
// the current run's budget (what it used, its wall clock; once exceeded it stays so): the
// procedure engine shares one budget among everything Lua runs at one simulated instant.
void ArmLimits(lua_State* thread, RunLimits* limits, bool reset = true);
// Removes the hook from `thread`.
void DisarmLimits(lua_State* thread);
// The run stops for now (the procedure yielded, a callback returned): the wall time until
// the next ArmLimits(..., reset = false) does not count into its budget.
void PauseLimits(RunLimits* limits);

// Runs a data file's chunk (a scenario, a campaign): stack [..., chunk] -> [..., result] or
// [..., message], with ProtectedCall under `limits` (armed for the call, wall time
// kDataFileWall_s when it sets none, the capped allocator's refusal fatal). Returns the
// status. Throws Interrupted ("<file>: interrupted by SIGTERM ...") when a signal stopped it.
inline constexpr double kDataFileWall_s = 10.0;
int RunDataChunk(lua_State* L, RunLimits& limits, const std::string& file);

// Marks the table at idx read-only for the sandbox's rawset (its __newindex is the caller's
// business: api_support.cpp's MakeReadOnly proxies). stack: unchanged.
void RegisterReadOnly(lua_State* L, int idx);
bool IsReadOnly(lua_State* L, int idx);

// The worst-case number of backtracking steps of string.find/match/gmatch/gsub(s, pattern):
// each unescaped quantifier outside a set multiplies by the choices it has ('?': 2;
// '*', '+', '-': #s + 1), and the start positions by #s + 1. Anchored patterns start once.
double PatternCost(std::string_view subject, std::string_view pattern);
inline constexpr double kMaxPatternCost = 1e9;

}  // namespace tiltops::scripting
