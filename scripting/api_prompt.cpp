// The procedure API: prompts and parameters (ask, confirm, param). Headless they never
// block: the --answer, else the default; in the console they wait for the operator.
#include "scripting/api_support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "control/session.hpp"

namespace tiltops::scripting {

namespace {

// The answer given for key (--answer KEY=VALUE), or nullptr.
const std::string* AnswerFor(const EngineState& e, std::string_view key) {
  for (auto it = e.options.answers.rbegin(); it != e.options.answers.rend(); ++it) {
    if (it->first == key) return &it->second;
  }
  return nullptr;
}

// 1 yes, 0 no, -1 neither.
int ParseYesNo(std::string_view s) {
  if (s == "yes" || s == "y" || s == "true" || s == "1" || s == "ok") return 1;
  if (s == "no" || s == "n" || s == "false" || s == "0") return 0;
  return -1;
}

int PromptCont(lua_State* L, int /*status*/, lua_KContext ctx) {
  EngineState* e = EngineOf(L);
  if (ctx == 1) {
    lua_pushboolean(L, ParseYesNo(e->prompt_answer) == 1);
  } else {
    lua_pushlstring(L, e->prompt_answer.data(), e->prompt_answer.size());
  }
  return 1;
}

// ask(key, text, default [, {choices = {...}, timeout_s = N}]) -> answer string
// confirm(key, text, default_bool [, {timeout_s = N}]) -> boolean
// Headless, never blocks: the --answer for key, else the default ("no answer given"); but
// when the operator file answers key later (a replayed console session), it waits as the
// console does.
int PromptImpl(lua_State* L, bool confirm) {
  const char* what = confirm ? "confirm" : "ask";
  lua_settop(L, 4);  // stack: [key, text, default, opts] (values pushed below go above)
  const char* key = luaL_checkstring(L, 1);
  const char* text = luaL_checkstring(L, 2);
  const char* def = nullptr;
  if (confirm) {
    luaL_checktype(L, 3, LUA_TBOOLEAN);
    def = lua_toboolean(L, 3) ? "yes" : "no";
  } else {
    def = lua_isnoneornil(L, 3) ? "" : luaL_tolstring(L, 3, nullptr);  // pushes
  }
  double timeout = HUGE_VAL;
  const char* choices[16] = {};
  int n_choices = 0;
  const int opts = 4;
  if (!lua_isnoneornil(L, opts)) {
    luaL_checktype(L, opts, LUA_TTABLE);
    if (lua_getfield(L, opts, "timeout_s") != LUA_TNIL) timeout = luaL_checknumber(L, -1);
    if (lua_getfield(L, opts, "choices") != LUA_TNIL) {
      luaL_checktype(L, -1, LUA_TTABLE);
      const int t = lua_gettop(L);
      for (lua_Integer i = 1; i <= 16 && lua_rawgeti(L, t, i) != LUA_TNIL; ++i) {
        choices[n_choices++] = luaL_checkstring(L, -1);  // stays on the stack: valid
      }
    }
  }
  EngineState* e = EngineOf(L);
  RequireProcedureBody(L, e, what);
  ErrorText err;
  bool yield = false;
  {
    try {
      e->CountCreated(Created::kEvent);
      auto valid = [&](const std::string& a) {
        if (confirm) return ParseYesNo(a) >= 0;
        if (n_choices == 0) return true;
        return std::any_of(choices, choices + n_choices, [&](const char* c) { return a == c; });
      };
      std::string choice_list;
      for (int i = 0; i < n_choices; ++i) choice_list += (i ? ", " : "") + std::string(choices[i]);
      if (!valid(def)) throw std::invalid_argument(std::string("default '") + def + "' is not one of " + choice_list);
      // A replay whose operator file answers this prompt later waits for that line, as the
      // console waited for the operator (the --answer and the default do not apply).
      const bool scheduled = e->AnswerScheduled(key);
      const std::string* given = scheduled ? nullptr : AnswerFor(*e, key);
      if (given != nullptr) {
        if (!valid(*given)) {
          throw std::invalid_argument("answer '" + *given + "' for " + key + " is not " +
                                      (confirm ? std::string("yes or no") : "one of " + choice_list));
        }
        e->prompt_answer = *given;
        e->Log(std::string(what) + " " + key + ": " + text + " -> " + *given + " (given by --answer)");
        e->prompts_log.push_back(std::string(key) + ": " + *given + " (given)");
      } else if (!e->options.interactive && !scheduled) {
        e->prompt_answer = def;
        e->Log(std::string(what) + " " + key + ": " + text + " -> " + def + " (no answer given: took default)");
        e->prompts_log.push_back(std::string(key) + ": " + def + " (default)");
      } else {
        e->prompt = Prompt{true, what, key, text, def, std::vector<std::string>(choices, choices + n_choices)};
        e->prompt_choices.assign(choices, choices + n_choices);
        e->BeginWait(WaitKind::kPrompt, e->session.time() + timeout, text);
        e->Log(std::string(what) + " " + key + ": " + text + " (default " + def + ")");
        yield = true;
      }
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "%s: %s", what, err.text);
  if (yield) return lua_yieldk(L, 0, confirm ? 1 : 0, PromptCont);
  return PromptCont(L, LUA_OK, confirm ? 1 : 0);
}

int L_ask(lua_State* L) { return PromptImpl(L, false); }
int L_confirm(lua_State* L) { return PromptImpl(L, true); }

// param(name, default): a procedure parameter from --answer NAME=VALUE, converted to the
// type of default; never prompts.
int L_param(lua_State* L) {
  const char* key = luaL_checkstring(L, 1);
  const int def_type = lua_type(L, 2);
  const std::string* given = AnswerFor(*EngineOf(L), key);
  if (given == nullptr) {
    lua_settop(L, 2);
    return 1;
  }
  lua_pushlstring(L, given->data(), given->size());  // stack: [key, default, text]
  if (def_type == LUA_TNUMBER) {
    if (lua_stringtonumber(L, lua_tostring(L, -1)) == 0) {
      return luaL_error(L, "param %s: '%s' is not a number", key, lua_tostring(L, -1));
    }
    return 1;
  }
  if (def_type == LUA_TBOOLEAN) {
    const int yn = ParseYesNo(lua_tostring(L, -1));
    if (yn < 0) return luaL_error(L, "param %s: '%s' is not yes or no", key, lua_tostring(L, -1));
    lua_pushboolean(L, yn);
    return 1;
  }
  return 1;
}


const ApiFunction kPromptGlobals[] = {
    {"ask", L_ask, "(key, text, default [, {choices = {...}, timeout_s = N}])",
     "Asks the operator; returns the answer string. Headless it never blocks: the `--answer KEY=VALUE`, else "
     "the default (\"no answer given: took default\"); a replayed operator file that answers `key` later is "
     "waited for, as the console waits for the operator (the clock runs on; the default after `timeout_s`)."},
    {"confirm", L_confirm, "(key, text, default_bool [, {timeout_s = N}])", "As `ask`, a yes/no answer: a boolean."},
    {"param", L_param, "(name, default)",
     "A procedure parameter from `--answer NAME=VALUE`, typed like `default`; never prompts."},
};

}  // namespace

const ApiLibrary& PromptGlobals() {
  static const ApiLibrary lib{nullptr, kPromptGlobals, "Operator prompts and parameters",
                              "In the console the dialog (`r` brings it back; Tab cycles through `choices`) sends "
                              "the answer as the operator line `answer KEY VALUE`, recorded in `operator.txt`."};
  return lib;
}

}  // namespace tiltops::scripting
