// The procedure API: commands. The Command userdata (a handle: id, kind, state, times,
// :wait(), :cancel()), cmd.* (the procedure's own commands), hold/release/held, and the
// argument specs that `tiltops check` validates against (procedures/README.md).
#include "scripting/api_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {

using control::CommandKind;
using control::CommandSource;
using control::CommandState;

namespace {

constexpr const char* kCommandMeta = "tiltops.Command";

struct CommandHandle {
  int id;
};


}  // namespace

void PushCommand(lua_State* L, int id) {
  auto* h = static_cast<CommandHandle*>(lua_newuserdatauv(L, sizeof(CommandHandle), 0));
  h->id = id;
  luaL_setmetatable(L, kCommandMeta);  // stack: [..., handle]
}

int CommandIdArg(lua_State* L, int idx, const char* what) {
  if (lua_type(L, idx) == LUA_TNUMBER) return static_cast<int>(luaL_checkinteger(L, idx));
  if (auto* h = static_cast<CommandHandle*>(luaL_testudata(L, idx, kCommandMeta))) return h->id;
  return luaL_error(L, "%s: expected a command id or handle, got %s", what, luaL_typename(L, idx));
}

// The command's value in user units: rate deg/s for pairs, deg for steps and the pitch,
// the polarity for the torquer.
namespace {

double UserValue(const control::Command& c, double v) {
  switch (c.kind) {
    case CommandKind::kTorquer: return v;
    default: return deg(v);
  }
}

void PushTimeOrNil(lua_State* L, double t) {
  if (std::isnan(t)) {
    lua_pushnil(L);
  } else {
    lua_pushnumber(L, t);
  }
}

int L_command_cancel(lua_State* L);
int L_command_wait(lua_State* L);

void PushValueOrNil(lua_State* L, const control::Command& c, double v) {
  PushTimeOrNil(L, std::isnan(v) ? v : UserValue(c, v));
}

// A handle's fields: what `c.NAME` reads and what `tiltops help api` says of it, one row each.
struct HandleField {
  const char* name;
  const char* doc;
  void (*push)(lua_State* L, const control::Command& c);
};
using C = control::Command;
const HandleField kHandleFields[] = {
    {"id", "the command's number (`cancel ID` at the console)", [](lua_State* L, const C& c) { lua_pushinteger(L, c.id); }},
    {"kind", "`pivot_pair`, `pivot_step`, `torquer`, `pitch_bias`, `pitch_ref`, ...",
     [](lua_State* L, const C& c) { PushView(L, control::ToString(c.kind)); }},
    {"source", "`plan`, `procedure`, `operator` or `ground_loop`",
     [](lua_State* L, const C& c) { PushView(L, control::ToString(c.source)); }},
    {"origin", "who sent it (the procedure's name, `operator`, ...)", [](lua_State* L, const C& c) { PushView(L, c.origin); }},
    {"state", "`planned`, `armed`, `sent`, `executed`, `cancelled` or `rejected`",
     [](lua_State* L, const C& c) { PushView(L, control::ToString(c.state)); }},
    {"open", "true until it is executed, cancelled or rejected", [](lua_State* L, const C& c) { lua_pushboolean(L, c.is_open()); }},
    {"reason", "why it is in its state (a rejection, a suspension)", [](lua_State* L, const C& c) { PushView(L, c.reason); }},
    {"why", "the sender's `why`", [](lua_State* L, const C& c) { PushView(L, c.why); }},
    {"t_tag", "when it is due, s", [](lua_State* L, const C& c) { lua_pushnumber(L, c.t_tag); }},
    {"t_created", "when it was submitted, s", [](lua_State* L, const C& c) { lua_pushnumber(L, c.t_created); }},
    {"t_armed", "when its value was finalised, s (nil: not yet)", [](lua_State* L, const C& c) { PushTimeOrNil(L, c.t_armed); }},
    {"t_sent", "when it was uplinked, s (nil: not yet)", [](lua_State* L, const C& c) { PushTimeOrNil(L, c.t_sent); }},
    {"t_executed", "when it was executed on board, s (nil: not yet)",
     [](lua_State* L, const C& c) { PushTimeOrNil(L, c.t_executed); }},
    {"t_closed", "when it was closed, s (nil: open)", [](lua_State* L, const C& c) { PushTimeOrNil(L, c.t_closed); }},
    {"planned", "the value planned: rate deg/s for pairs, deg for steps and the pitch, the polarity",
     [](lua_State* L, const C& c) { PushValueOrNil(L, c, c.planned); }},
    {"final", "the value sent (a closed-loop pair's rate is finalised when armed)",
     [](lua_State* L, const C& c) { PushValueOrNil(L, c, c.final_value); }},
    {"rate_deg_s", "a pair's rate, deg/s", [](lua_State* L, const C& c) { lua_pushnumber(L, deg(c.rate)); }},
    {"tau_s", "a pair's pulse length, s", [](lua_State* L, const C& c) { lua_pushnumber(L, c.tau); }},
    {"deg", "the pivot motion of a pair or step, or the pitch bias, deg",
     [](lua_State* L, const C& c) {
       lua_pushnumber(L, c.kind == CommandKind::kPivotPair ? deg(c.pivot_delta()) : deg(c.value));
     }},
    {"polarity", "a torquer command's polarity (-1, 0, +1)", [](lua_State* L, const C& c) { lua_pushinteger(L, c.polarity); }},
    {"closed_loop", "a pair whose rate comes from the estimated roll (Eq. 37)",
     [](lua_State* L, const C& c) { lua_pushboolean(L, c.closed_loop); }},
    {"verification", "`-` (no check), `pending`, `verified` or `failed`: the command against telemetry",
     [](lua_State* L, const C& c) { PushView(L, control::ToString(c.verification)); }},  // issue 11
    {"verification_reason", "what telemetry showed", [](lua_State* L, const C& c) { PushView(L, c.verification_reason); }},
    {"t_verified", "when it was verified or failed, s (nil: not yet)",
     [](lua_State* L, const C& c) { PushTimeOrNil(L, c.t_verified); }},
};

const ApiFunction kHandleMethods[] = {
    {"wait", L_command_wait, "([timeout_s])",
     "Waits until the command is closed (executed, cancelled or rejected) or the timeout passed; returns "
     "`state, reason`."},
    {"cancel", L_command_cancel, "([why])", "Cancels an open command: `true, message` or `nil, message`."},
};

int L_command_index(lua_State* L) {
  auto* h = static_cast<CommandHandle*>(luaL_checkudata(L, 1, kCommandMeta));
  const char* key = luaL_checkstring(L, 2);
  for (const ApiFunction& m : kHandleMethods) {
    if (std::strcmp(key, m.name) == 0) {
      lua_pushcfunction(L, m.fn);
      return 1;
    }
  }
  const control::Command* c = EngineOf(L)->session.queue().Find(h->id);
  if (c == nullptr) return luaL_error(L, "command #%d does not exist", h->id);
  for (const HandleField& f : kHandleFields) {
    if (std::strcmp(key, f.name) == 0) {
      f.push(L, *c);
      return 1;
    }
  }
  return luaL_error(L, "command #%d has no field '%s'", h->id, key);
}

int L_command_tostring(lua_State* L) {
  auto* h = static_cast<CommandHandle*>(luaL_checkudata(L, 1, kCommandMeta));
  const control::Command* c = EngineOf(L)->session.queue().Find(h->id);
  if (c == nullptr) {
    lua_pushfstring(L, "command #%d (unknown)", h->id);
    return 1;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "#%d %s %s by %s at t=%.1f s", c->id, std::string(control::ToString(c->kind)).c_str(),
                std::string(control::ToString(c->state)).c_str(), std::string(control::ToString(c->source)).c_str(),
                c->t_tag);
  lua_pushstring(L, buf);
  return 1;
}

int L_command_eq(lua_State* L) {
  auto* a = static_cast<CommandHandle*>(luaL_checkudata(L, 1, kCommandMeta));
  auto* b = static_cast<CommandHandle*>(luaL_checkudata(L, 2, kCommandMeta));
  lua_pushboolean(L, a->id == b->id);
  return 1;
}


}  // namespace

int CancelCommand(lua_State* L, int id, int why_idx) {
  EngineState* e = EngineOf(L);
  const char* why = luaL_optstring(L, why_idx, "");
  bool ok = false;
  char msg[300] = {0};
  ErrorText err;
  {
    try {
      const control::SubmitResult r = e->session.Cancel(id, CommandSource::kProcedure, e->name, why);
      ok = r.ok;
      std::snprintf(msg, sizeof msg, "%s", r.message.c_str());
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "cancel: %s", err.text);
  if (ok) {
    lua_pushboolean(L, 1);
    lua_pushstring(L, msg);
  } else {
    lua_pushnil(L);
    lua_pushstring(L, msg);
  }
  return 2;
}

namespace {

int L_command_cancel(lua_State* L) {
  auto* h = static_cast<CommandHandle*>(luaL_checkudata(L, 1, kCommandMeta));
  return CancelCommand(L, h->id, 2);
}

int CommandWaitCont(lua_State* L, int /*status*/, lua_KContext ctx) {
  const control::Command* c = EngineOf(L)->session.queue().Find(static_cast<int>(ctx));
  if (c == nullptr) return luaL_error(L, "wait: command #%d does not exist", static_cast<int>(ctx));
  PushView(L, control::ToString(c->state));
  PushView(L, c->reason);
  return 2;
}

// handle:wait([timeout_s]) -> state, reason once the command is executed, cancelled or
// rejected (or the timeout passed: its state then is still open).
int L_command_wait(lua_State* L) {
  auto* h = static_cast<CommandHandle*>(luaL_checkudata(L, 1, kCommandMeta));
  const double timeout = luaL_optnumber(L, 2, HUGE_VAL);
  EngineState* e = EngineOf(L);
  RequireProcedureBody(L, e, "wait");
  if (!(timeout >= 0.0)) return luaL_error(L, "wait: timeout must be >= 0 s");
  const control::Command* c = e->session.queue().Find(h->id);
  if (c == nullptr) return luaL_error(L, "wait: command #%d does not exist", h->id);
  if (!c->is_open()) return CommandWaitCont(L, LUA_OK, h->id);
  ErrorText err;
  {
    try {
      e->wait_command = h->id;
      e->BeginWait(WaitKind::kCommand, e->session.time() + timeout, "command #" + std::to_string(h->id));
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "wait: %s", err.text);
  return lua_yieldk(L, 0, h->id, CommandWaitCont);
}

// --------------------------------------------------------------------------- commands

struct CommandArgs {
  bool has[6] = {};
  double number[6] = {};
  bool boolean[6] = {};
  const char* string[6] = {};
};

// Validates the argument table at idx against spec; values stay valid while it is on the
// stack. `what` names the call for messages ("cmd.pivot_step").
CommandArgs ReadCommandArgs(lua_State* L, int idx, const CommandSpec& spec, const char* what) {
  CommandArgs a;
  if (lua_isnoneornil(L, idx)) {
    lua_newtable(L);
    lua_replace(L, idx);
  }
  luaL_checktype(L, idx, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {  // stack: [..., key, value]
    bool known = false;
    if (lua_type(L, -2) == LUA_TSTRING) {
      const char* key = lua_tostring(L, -2);
      for (const ArgSpec& s : spec.args) known = known || (s.name != nullptr && std::strcmp(s.name, key) == 0);
    }
    if (!known) {
      const char* key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : luaL_typename(L, -2);
      char names[200];
      std::snprintf(names, sizeof names, "%s", ArgNames(spec).c_str());
      luaL_error(L, "%s: unknown argument '%s' (expected %s)", what, key, names);
    }
    lua_pop(L, 1);
  }
  for (size_t i = 0; i < spec.args.size() && spec.args[i].name != nullptr; ++i) {
    const ArgSpec& s = spec.args[i];
    const int type = lua_getfield(L, idx, s.name);  // stack: [..., value] (kept: strings stay valid)
    if (type == LUA_TNIL) {
      if (s.required) luaL_error(L, "%s: argument '%s' is required", what, s.name);
      continue;
    }
    a.has[i] = true;
    if (s.lua_type == -1) {
      char label[80];
      std::snprintf(label, sizeof label, "%s: %s", what, s.name);
      a.number[i] = TimeArg(L, lua_gettop(L), label);
    } else if (type != s.lua_type) {
      luaL_error(L, "%s: argument '%s' must be a %s, got %s", what, s.name, lua_typename(L, s.lua_type),
                 luaL_typename(L, -1));
    } else if (type == LUA_TNUMBER) {
      a.number[i] = lua_tonumber(L, -1);
      if (!std::isfinite(a.number[i])) luaL_error(L, "%s: argument '%s' must be finite", what, s.name);
    } else if (type == LUA_TBOOLEAN) {
      a.boolean[i] = lua_toboolean(L, -1) != 0;
    } else {
      a.string[i] = lua_tostring(L, -1);
    }
  }
  return a;
}


}  // namespace

int ArgIndex(const CommandSpec& spec, const char* name) {
  for (size_t i = 0; i < spec.args.size() && spec.args[i].name != nullptr; ++i) {
    if (std::strcmp(spec.args[i].name, name) == 0) return static_cast<int>(i);
  }
  return -1;
}

// Submits spec's command from the arguments at args_idx; t_tag: NaN = the 'at' argument or
// now. Returns handle, or nil, message, handle when it is rejected.
int SubmitCommand(lua_State* L, const CommandSpec& spec, int args_idx, CommandSource source, double t_tag,
                  const char* what) {
  EngineState* e = EngineOf(L);
  if (e == nullptr || !e->active()) return luaL_error(L, "%s: no procedure is running", what);
  const CommandArgs a = ReadCommandArgs(L, args_idx, spec, what);
  auto num = [&](const char* n, double def) {
    const int i = ArgIndex(spec, n);
    return i >= 0 && a.has[i] ? a.number[i] : def;
  };
  auto has = [&](const char* n) {
    const int i = ArgIndex(spec, n);
    return i >= 0 && a.has[i];
  };
  const int i_why = ArgIndex(spec, "why");
  const char* why = i_why >= 0 && a.has[i_why] ? a.string[i_why] : nullptr;
  if (spec.kind == CommandKind::kPivotPair && has("rate_deg_s") && has("closed_loop") &&
      a.boolean[ArgIndex(spec, "closed_loop")]) {
    return luaL_error(L, "%s: give rate_deg_s (open loop) or closed_loop = true (rate from the estimate), not both", what);
  }
  if (spec.kind == CommandKind::kTorquer) {
    const double p = num("polarity", 0.0);
    if (p != std::floor(p)) return luaL_error(L, "%s: polarity must be -1, 0 or +1, got %f", what, p);
  }
  bool ok = false;
  int id = 0;
  char msg[400] = {0};
  ErrorText err;
  {
    try {
      control::CommandRequest r;
      r.kind = spec.kind;
      r.source = source;
      r.origin = e->name;
      r.t_tag = std::isnan(t_tag) ? num("at", control::kNaN) : t_tag;
      if (why != nullptr) r.why = why;
      switch (spec.kind) {
        case CommandKind::kPivotPair:
          r.closed_loop = !has("rate_deg_s");
          r.rate = has("rate_deg_s") ? rad(num("rate_deg_s", 0.0)) : control::kNaN;
          r.tau = num("tau_s", control::kNaN);
          break;
        case CommandKind::kPivotStep:
        case CommandKind::kPitchBias: r.value = rad(num("deg", 0.0)); break;
        case CommandKind::kTorquer: r.polarity = static_cast<int>(num("polarity", 0.0)); break;
        case CommandKind::kPitchReference:
          r.value = rad(num("deg", 0.0));
          r.rate = rad(num("rate_deg_s", 0.0));
          break;
      }
      if (spec.kind == CommandKind::kTorquer && source == CommandSource::kProcedure && std::isnan(r.t_tag)) {
        // As at the operator's command line: a forced polarity takes the Eq. 32 logic out.
        e->session.SetTorquerAuto(false, CommandSource::kProcedure, e->name);
      }
      e->CountCreated(Created::kCommand);
      const control::SubmitResult res = e->session.Submit(r);
      ok = res.ok;
      id = res.id;
      std::snprintf(msg, sizeof msg, "%s", res.message.c_str());
      if (ok) ++e->commands_sent;
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "%s: %s", what, err.text);
  if (ok) {
    PushCommand(L, id);
    return 1;
  }
  lua_pushnil(L);
  lua_pushfstring(L, "%s rejected: %s", what, msg);
  PushCommand(L, id);
  return 3;
}

// cmd.<name>{...}: upvalue 1 = index into CommandSpecs().
namespace {

// cmd.<name>{...}: one function per command of CommandSpecs().
int SubmitNamed(lua_State* L, const char* name) {
  const CommandSpec& spec = *FindCommandSpec(name);
  char what[64];
  std::snprintf(what, sizeof what, "cmd.%s", spec.name);
  return SubmitCommand(L, spec, 1, CommandSource::kProcedure, control::kNaN, what);
}
int L_cmd_pivot_pair(lua_State* L) { return SubmitNamed(L, "pivot_pair"); }
int L_cmd_pivot_step(lua_State* L) { return SubmitNamed(L, "pivot_step"); }
int L_cmd_torquer(lua_State* L) { return SubmitNamed(L, "torquer"); }
int L_cmd_pitch_bias(lua_State* L) { return SubmitNamed(L, "pitch_bias"); }

int L_cmd_torquer_mode(lua_State* L) {
  EngineState* e = EngineOf(L);
  const char* mode = luaL_checkstring(L, 1);
  const bool automatic = std::strcmp(mode, "auto") == 0;
  if (!automatic && std::strcmp(mode, "manual") != 0) {
    return luaL_error(L, "cmd.torquer_mode: expected \"auto\" or \"manual\", got \"%s\"", mode);
  }
  ErrorText err;
  {
    try {
      e->session.SetTorquerAuto(automatic, CommandSource::kProcedure, e->name);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "cmd.torquer_mode: %s", err.text);
  return 0;
}

int L_cmd_pivot_schedule(lua_State* L) {
  EngineState* e = EngineOf(L);
  const char* mode = luaL_checkstring(L, 1);
  const bool on = std::strcmp(mode, "auto") == 0;
  if (!on && std::strcmp(mode, "off") != 0) {
    return luaL_error(L, "cmd.pivot_schedule: expected \"auto\" (the ground loop's) or \"off\" (a plan's), got \"%s\"",
                      mode);
  }
  ErrorText err;
  {
    try {
      e->session.SetPivotAutoschedule(on, CommandSource::kProcedure, e->name);
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "cmd.pivot_schedule: %s", err.text);
  return 0;
}

// hold/release/held: "pitch", "pivot", "torquer" or "all". Returns how many axes.
int CheckAxes(lua_State* L, int idx, const char* what, control::Axis out[3]) {
  const char* name = luaL_checkstring(L, idx);
  if (std::strcmp(name, "all") == 0) {
    out[0] = control::Axis::kPitch;
    out[1] = control::Axis::kPivot;
    out[2] = control::Axis::kTorquer;
    return 3;
  }
  const auto a = control::ParseAxis(name);
  if (!a) return luaL_error(L, "%s: unknown axis '%s' (pivot, pitch, torquer or all)", what, name);
  out[0] = *a;
  return 1;
}

int HoldOrRelease(lua_State* L, bool hold) {
  EngineState* e = EngineOf(L);
  control::Axis axes[3];
  const int n = CheckAxes(L, 1, hold ? "hold" : "release", axes);
  ErrorText err;
  {
    try {
      for (int i = 0; i < n; ++i) {
        if (hold) {
          e->session.Hold(axes[i], CommandSource::kProcedure, e->name);
        } else {
          e->session.Release(axes[i], CommandSource::kProcedure, e->name);
        }
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "%s: %s", hold ? "hold" : "release", err.text);
  return 0;
}

int L_hold(lua_State* L) { return HoldOrRelease(L, true); }
int L_release(lua_State* L) { return HoldOrRelease(L, false); }

int L_held(lua_State* L) {
  control::Axis axes[3];
  const int n = CheckAxes(L, 1, "held", axes);
  bool all = true;
  for (int i = 0; i < n; ++i) all = all && EngineOf(L)->session.held(axes[i]);
  lua_pushboolean(L, all);
  return 1;
}


constexpr const char* kHoldDoc =
    "`axis` is `\"pivot\"`, `\"pitch\"`, `\"torquer\"` or `\"all\"`: automatic commanding of the axis suspended "
    "(hold) or resumed (release). Only operator commands pass a held axis: a procedure's own commands on it are "
    "suspended too.";

// The arguments of cmd.pivot_pair etc. are CommandSpecs() (below): `tiltops check` validates them and the
// tests hold each `args` here to name every one of them.
const ApiFunction kCmd[] = {
    {"pivot_pair", L_cmd_pivot_pair, "{[rate_deg_s, tau_s, closed_loop, at, why]}",
     "A pivot pulse pair (every argument optional): open loop at `rate_deg_s`, or (none, or `closed_loop = true`) closed loop, the rate "
     "from the estimated roll when it is armed (Eq. 37); `tau_s` the pulse length. Returns a command handle, or "
     "`nil, message, handle` when the session rejects it at once (so `assert(cmd.x{...})` stops on it)."},
    {"pivot_step", L_cmd_pivot_step, "{deg = D [, at = T] [, why = W]}",
     "One pivot pulse of `deg` at the rate limit. Returns a handle (as `cmd.pivot_pair`)."},
    {"torquer", L_cmd_torquer, "{polarity = P [, at = T] [, why = W]}",
     "Forces the torquer polarity -1, 0 or +1; forcing one now sets the torquer manual (as at the console). "
     "Returns a handle."},
    {"pitch_bias", L_cmd_pitch_bias, "{deg = D [, at = T] [, why = W]}", "Biases the pitch reference by `deg`. Returns a handle."},
    {"torquer_mode", L_cmd_torquer_mode, "(\"auto\"|\"manual\")", "The Eq. 32 yaw logic on or off."},
    {"pivot_schedule", L_cmd_pivot_schedule, "(\"auto\"|\"off\")",
     "The ground loop's own pivot pairs on or off (off when a plan schedules them)."},
    {"hold", L_hold, "(axis)", "As the global `hold`."},
    {"release", L_release, "(axis)", "As the global `release`."},
};

const ApiFunction kCommandGlobals[] = {
    {"hold", L_hold, "(axis)", kHoldDoc},
    {"release", L_release, "(axis)", "Resumes automatic commanding of `axis` (as `hold`)."},
    {"held", L_held, "(axis)", "Whether `axis` (every axis, for `\"all\"`) is held."},
};

}  // namespace

int HeldStatus(lua_State* L) { return L_held(L); }

void RegisterCommandMeta(lua_State* L) {
  luaL_newmetatable(L, kCommandMeta);       // stack: [mt]
  lua_pushcfunction(L, L_command_index);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, L_command_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pushcfunction(L, L_command_eq);
  lua_setfield(L, -2, "__eq");
  lua_pushliteral(L, "command");
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 1);                            // stack: []
}

const std::vector<CommandSpec>& CommandSpecs() {
  static const std::vector<CommandSpec> specs = {
      {"pivot_pair", CommandKind::kPivotPair,
       {{{"rate_deg_s", LUA_TNUMBER, false},
         {"tau_s", LUA_TNUMBER, false},
         {"closed_loop", LUA_TBOOLEAN, false},
         {"at", -1, false},
         {"why", LUA_TSTRING, false},
         {nullptr, 0, false}}}},
      {"pivot_step", CommandKind::kPivotStep,
       {{{"deg", LUA_TNUMBER, true}, {"at", -1, false}, {"why", LUA_TSTRING, false}, {nullptr, 0, false}}}},
      {"torquer", CommandKind::kTorquer,
       {{{"polarity", LUA_TNUMBER, true}, {"at", -1, false}, {"why", LUA_TSTRING, false}, {nullptr, 0, false}}}},
      {"pitch_bias", CommandKind::kPitchBias,
       {{{"deg", LUA_TNUMBER, true}, {"at", -1, false}, {"why", LUA_TSTRING, false}, {nullptr, 0, false}}}},
  };
  return specs;
}

const CommandSpec* FindCommandSpec(std::string_view name) {
  for (const CommandSpec& s : CommandSpecs()) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

std::string ArgNames(const CommandSpec& spec) {
  std::string out;
  for (const ArgSpec& a : spec.args) {
    if (a.name == nullptr) break;
    out += (out.empty() ? "" : ", ") + std::string(a.name);
  }
  return out;
}

const ApiLibrary& CmdLibrary() {
  static const ApiLibrary lib{
      "cmd", kCmd, "Commands",
      "Every command goes through the session's one command path: validated like any other, logged with its "
      "source (`procedure` for `cmd.*`, `plan` for `schedule.at`), suspended when its axis is held by the "
      "operator. `at` is a time or time tag (default now), `why` a text for the log. A command rejected when it "
      "is sent (the pivot would pass its limit) shows it in its handle's state."};
  return lib;
}

const ApiLibrary& CommandGlobals() {
  static const ApiLibrary lib{nullptr, kCommandGlobals, "Holding an axis", ""};
  return lib;
}

std::span<const ApiFunction> CommandHandleMethods() { return kHandleMethods; }

std::vector<ApiField> CommandHandleFields() {
  std::vector<ApiField> out;
  for (const HandleField& f : kHandleFields) out.push_back({f.name, f.doc});
  return out;
}

}  // namespace tiltops::scripting
