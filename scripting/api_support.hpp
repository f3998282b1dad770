// Internal to scripting/: what every binding file of the procedure API (api_*.cpp) uses.
//
// Rules of the binding files (STYLE.md, "The Lua bridge"):
//   - Arguments are read first (luaL_check* may raise); C++ work happens in a scope with a
//     try, any message is copied into an ErrorText, the scope is left, and only then is
//     luaL_error called: a longjmp never skips a destructor.
//   - Functions that suspend the procedure (wait, wait_for, ask, ...) record what they wait
//     for in the EngineState and lua_yield(k); a continuation pushes what the wait produced.
//   - Every table a procedure can reach is a read-only proxy (__newindex raises).
//   - Each library is one ApiLibrary: its name and its table of ApiFunctions (name, C
//     function, arguments, doc string). OpenProcedureApi binds them, `tiltops check` reads the
//     same tables (ApiTables()) and `tiltops help api` prints them (api_docs.cpp): a function
//     cannot be bound without being documented.
#pragma once

#include <lua.hpp>

#include <cstdio>
#include <exception>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scripting/procedure_api.hpp"

namespace tiltops::scripting {

// One function of the procedure API: what binds it and what documents it, in one row.
struct ApiFunction {
  const char* name;   // "max_abs"
  lua_CFunction fn;
  const char* args;   // how it is called, after the name: "(name, window_s)", "{deg = D [, at, why]}"
  const char* doc;    // what it does and returns (one paragraph; `code` in backquotes)
};

// One library of the procedure API.
struct ApiLibrary {
  const char* name;                      // the table ("tlm"); nullptr: the functions are globals
  std::span<const ApiFunction> functions;
  const char* title;                     // the section of `tiltops help api` ("Telemetry")
  const char* doc;                       // the section's introduction ("" for none)
  lua_CFunction call = nullptr;          // the table's __call (tlm(name), watchdog(fn)), if any
  const char* call_args = nullptr;       // with call: "(name)"
  const char* call_doc = nullptr;        // with call: what the call does
};

// The libraries, one per binding file.
const ApiLibrary& TimeGlobals();       // api_time.cpp: now, utc, fmt_time, run_end, ref, ...
const ApiLibrary& OrbitLibrary();      // api_time.cpp: orbit.*
const ApiLibrary& PivotLibrary();      // api_time.cpp: pivot.* (the ideal pivot, pair prediction)
const ApiLibrary& TlmLibrary();        // api_tlm.cpp: tlm.*, tlm(name)
const ApiLibrary& TlmGlobals();        // api_tlm.cpp: truth
const ApiLibrary& CmdLibrary();        // api_command.cpp: cmd.*
const ApiLibrary& CommandGlobals();    // api_command.cpp: hold, release, held
const ApiLibrary& ScheduleLibrary();   // api_schedule.cpp: schedule.*
const ApiLibrary& WaitGlobals();       // api_wait.cpp: wait, wait_until, wait_for
const ApiLibrary& CheckGlobals();      // api_check.cpp: check, require_that, abort, log, print
const ApiLibrary& PromptGlobals();     // api_prompt.cpp: ask, confirm, param
const ApiLibrary& WatchdogLibrary();   // api_watchdog.cpp: watchdog(fn), watchdog.stop
const ApiLibrary& OutputLibrary();     // api_output.cpp: output.*
const ApiLibrary& RequireGlobals();    // api_require.cpp: require, test
const ApiLibrary& StatusLibrary();     // api_status.cpp: status.*
const ApiLibrary& EkfLibrary();        // api_detection.cpp: ekf.* (Earth-sensor mask, issue 11)
const ApiLibrary& DetectionLibrary();  // api_detection.cpp: detection.* (issue 11)
const ApiLibrary& AxisLibrary();       // api_axis.cpp: axis.claim/release/holder (issue 29)

// A command handle's methods (c:wait, c:cancel) and fields (c.state, ...), for the docs.
struct ApiField {
  const char* name;
  const char* doc;
};
std::span<const ApiFunction> CommandHandleMethods();
std::vector<ApiField> CommandHandleFields();

// The Command userdata's metatable (api_command.cpp). stack: unchanged.
void RegisterCommandMeta(lua_State* L);
// A handle of command id. stack: [...] -> [..., handle]
void PushCommand(lua_State* L, int id);
// A command id or handle at idx.
int CommandIdArg(lua_State* L, int idx, const char* what);
// Cancels command id; pushes (true, msg) or (nil, msg).
int CancelCommand(lua_State* L, int id, int why_idx);
// spec's command from the arguments at args_idx; t_tag: NaN = the 'at' argument or now.
// Returns handle, or nil, message, handle when it is rejected (api_command.cpp).
int SubmitCommand(lua_State* L, const CommandSpec& spec, int args_idx, control::CommandSource source, double t_tag,
                  const char* what);
int ArgIndex(const CommandSpec& spec, const char* name);
// held(axis): status.held is the same function (api_command.cpp).
int HeldStatus(lua_State* L);

// scenario: the read-only table of the session's scenario (api_scenario.cpp).
// stack: [..., api] -> [..., api] with api.scenario set.
void BuildScenarioTable(lua_State* L, const control::Session& s);

// The prelude (api_prelude.cpp, procedure_prelude.lua): step, precondition, wait_check and
// the pcall wrappers, run over the API table at api_index. keep_docs: leaves the prelude's
// list of docs ({name, args, doc} per function) on the stack and returns 1; else 0.
int RunPrelude(lua_State* L, int api_index, bool keep_docs = false);
inline constexpr const char* kPreludeName = "=[procedure api]";

// Records a check; raises on an internal error (api_check.cpp).
void RecordCheck(lua_State* L, bool passed, const char* text, bool fatal);
// Stops the procedure from inside: the message is sticky (pcall cannot keep it going).
// level: which caller the location names. Never returns.
int RaiseFatal(lua_State* L, StopKind kind, int level, const char* fmt, const char* text);
int LogText(lua_State* L);  // log(fmt, ...) (api_check.cpp)

// --- what `tiltops help api` prints (api_docs.cpp), read from the tables that bind ---

// Every library, in the order they are opened (procedure_api.cpp).
const std::vector<const ApiLibrary*>& ApiLibraries();
// Lua's own base functions a procedure has ({name, arguments}) and its standard libraries
// ({name, doc}) (procedure_api.cpp).
std::span<const ApiField> BaseFunctions();
std::span<const ApiField> StandardLibraries();
// What the prelude defines, from the docs it returns (procedure_prelude.lua).
struct PreludeDoc {
  std::string name, args, doc;
};
const std::vector<PreludeDoc>& PreludeDocs();
// `scenario`'s doc (api_scenario.cpp, beside BuildScenarioTable): it names every field.
extern const char* const kScenarioTableDoc;

// --- helpers (api_support.cpp) ---

// A message copied out of a C++ scope, raised after the scope is left.
struct ErrorText {
  char text[1024] = {0};
  bool set = false;
  void From(const std::exception& e) { Set(e.what()); }
  void Set(const char* s) {
    std::snprintf(text, sizeof text, "%s", s);
    set = true;
  }
};

// The coroutine of the running procedure, or an error naming `what` (wait() in a watchdog...).
void RequireProcedureBody(lua_State* L, EngineState* e, const char* what);
// A time argument: seconds since the start, or a time tag such as "+30m".
double TimeArg(lua_State* L, int idx, const char* what);
// TimeArg, or now when absent.
double OptTime(lua_State* L, int idx, const char* what);
// Text from (fmt, ...): string.format when there are arguments after fmt. May raise (a bad
// format is the caller's error); pushes the text (nullptr and nothing pushed when absent).
const char* FormatText(lua_State* L, int first);

void PushView(lua_State* L, std::string_view v);
void SetNumber(lua_State* L, const char* k, double v);
void SetString(lua_State* L, const char* k, std::string_view v);
void SetBool(lua_State* L, const char* k, bool v);

// stack: [..., t] -> [..., proxy]; call_fn: optional __call.
void MakeReadOnly(lua_State* L, const char* name, lua_CFunction call_fn = nullptr);
// Read-only all the way down (scenario, nested parameter tables). stack: [t] -> [proxy]
void MakeReadOnlyDeep(lua_State* L, const char* name);

}  // namespace tiltops::scripting
