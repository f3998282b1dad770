// Campaign files -> Campaign -> RunSpecs -> derived scenarios (see campaign_file.hpp).
//
// As for scenarios, no Lua error may longjmp over a C++ destructor: the file is evaluated
// inside one protected call, its result copied into a nlohmann::json tree with raw,
// non-raising Lua API calls, the state closed, and only then checked in C++.
//
// Random draws are ours, not <random>'s distributions (whose output differs between
// standard libraries): SplitMix64 (Steele, Lea & Flood 2014) seeded from (seed0, run),
// 53-bit uniforms, Box–Muller normals. A campaign's runs are the same on every machine.
#include "util/time_grammar.hpp"
#include "campaign/campaign_file.hpp"

#include <algorithm>
#include <cctype>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "campaign/campaign_slurm.hpp"
#include "scripting/lua_util.hpp"
#include "scripting/sandbox.hpp"
#include "scripting/scenario_loader.hpp"
#include "util/input_file.hpp"

namespace tiltops::campaign {

using namespace scripting;  // the Lua sandbox and the headless run this room drives
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// A value as a message shows it: JSON text with bytes that are not UTF-8 replaced (dump()
// throws a type_error on them, which named neither file nor field), at most ~100 characters.
std::string Shown(const Json& v) {
  const std::string text = v.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() <= 100) return text;
  return text.substr(0, 100) + "… (" + std::to_string(text.size()) + " characters)";
}

constexpr int kMaxInstructions = 10'000'000;
constexpr std::size_t kMemoryLimitBytes = std::size_t{64} << 20;
constexpr int kMaxDepth = 16;
constexpr long kMaxRuns = 1'000'000;

std::string Number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

// ----- Evaluation in the sandbox.

int StrictIndex(lua_State* L) {
  // stack: [env, key]
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(1)) == LUA_TNIL && lua_type(L, 2) == LUA_TSTRING) {
    return luaL_error(L,
                      "undefined global '%s' (a campaign sees normal, uniform, choice and the "
                      "base, math, string, table, utf8 and coroutine libraries)",
                      lua_tostring(L, 2));
  }
  return 1;
}

// normal(mu, sigma), uniform(a, b): { distribution = "normal", 0, 0.3 }. Checks are done
// in C++ later, where the message can name the entry.
int MakeTwoNumber(lua_State* L, const char* kind) {
  const lua_Number a = luaL_checknumber(L, 1);
  const lua_Number b = luaL_checknumber(L, 2);
  lua_createtable(L, 2, 1);            // stack: [a, b, t]
  lua_pushstring(L, kind);
  lua_setfield(L, -2, "distribution");
  lua_pushnumber(L, a);
  lua_rawseti(L, -2, 1);
  lua_pushnumber(L, b);
  lua_rawseti(L, -2, 2);
  return 1;
}
int Normal(lua_State* L) { return MakeTwoNumber(L, "normal"); }
int Uniform(lua_State* L) { return MakeTwoNumber(L, "uniform"); }
// choice{ "paper", "momentum" }: { distribution = "choice", values = { ... } }
int Choice(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_createtable(L, 0, 2);            // stack: [values, t]
  lua_pushstring(L, "choice");
  lua_setfield(L, -2, "distribution");
  lua_pushvalue(L, 1);
  lua_setfield(L, -2, "values");
  return 1;
}

int OpenCampaignSandbox(lua_State* L) {
  OpenSandboxLibs(L);
  lua_pushnil(L);
  lua_setglobal(L, "print");
  const luaL_Reg kConstructors[] = {{"normal", Normal}, {"uniform", Uniform}, {"choice", Choice}, {nullptr, nullptr}};
  lua_pushglobaltable(L);
  luaL_setfuncs(L, kConstructors, 0);
  lua_pop(L, 1);
  lua_newtable(L);                      // stack: [env]
  lua_createtable(L, 0, 1);             // stack: [env, mt]
  lua_pushglobaltable(L);
  lua_pushcclosure(L, StrictIndex, 1);  // stack: [env, mt, StrictIndex]
  lua_setfield(L, -2, "__index");
  lua_setmetatable(L, -2);              // stack: [env]
  return 1;
}

// Raw, non-raising copy of the value at idx. Throws std::invalid_argument.
Json ToJson(lua_State* L, int idx, const std::string& where, int depth, const std::string& file) {
  const auto fail = [&](const std::string& what) { return std::invalid_argument("campaign " + file + ": " + where + " " + what); };
  switch (lua_type(L, idx)) {
    case LUA_TBOOLEAN: return Json(lua_toboolean(L, idx) != 0);
    case LUA_TNUMBER:
      if (lua_isinteger(L, idx)) return Json(static_cast<std::int64_t>(lua_tointeger(L, idx)));
      return Json(static_cast<double>(lua_tonumber(L, idx)));
    case LUA_TSTRING: {
      std::size_t len = 0;
      const char* s = lua_tolstring(L, idx, &len);
      return Json(std::string(s, len));
    }
    case LUA_TTABLE: break;
    default: throw fail(std::string("must be data, got ") + luaL_typename(L, idx));
  }
  if (depth > kMaxDepth || !lua_checkstack(L, 4)) throw fail("is nested too deeply");
  idx = lua_absindex(L, idx);
  Json fields = Json::object();
  std::map<lua_Integer, Json> items;
  lua_pushnil(L);                  // stack: [..., nil]
  while (lua_next(L, idx) != 0) {  // stack: [..., key, value]
    if (lua_type(L, -2) == LUA_TSTRING) {
      const std::string key = lua_tostring(L, -2);
      fields[key] = ToJson(L, -1, where + "." + key, depth + 1, file);
    } else if (lua_type(L, -2) == LUA_TNUMBER && lua_isinteger(L, -2)) {
      const lua_Integer k = lua_tointeger(L, -2);
      items.emplace(k, ToJson(L, -1, where + "[" + std::to_string(k) + "]", depth + 1, file));
    } else {
      throw fail(std::string("has a key of type ") + luaL_typename(L, -2));
    }
    lua_pop(L, 1);                 // stack: [..., key]
  }
  if (!items.empty()) {
    if (items.begin()->first != 1 || items.rbegin()->first != static_cast<lua_Integer>(items.size())) {
      throw fail("is a list with gaps (positions must be 1..n)");
    }
    if (!fields.empty() && !(fields.size() == 1 && fields.contains("distribution"))) {
      throw fail("mixes list entries and named fields");
    }
    Json list = Json::array();
    for (auto& [k, v] : items) list.push_back(std::move(v));
    if (fields.empty()) return list;
    fields["args"] = std::move(list);  // normal(mu, sigma) / uniform(a, b)
  }
  return fields;
}

Json Evaluate(const std::string& source, const std::string& file) {
  const LuaStatePtr state = NewLuaState(kMemoryLimitBytes);
  lua_State* L = state.get();
  lua_pushcfunction(L, OpenCampaignSandbox);
  if (ProtectedCall(L, 0, 1) != LUA_OK) {
    throw std::runtime_error("campaign " + file + ": cannot set up the Lua sandbox: " + ToMessage(L, -1));
  }
  if (LoadText(L, source, "@" + file) != LUA_OK) throw std::invalid_argument("campaign " + ToMessage(L, -1));
  lua_pushvalue(L, -2);      // stack: [env, chunk, env]
  lua_setupvalue(L, -2, 1);  // stack: [env, chunk]
  RunLimits limits;          // the one count hook (scripting/sandbox.hpp)
  limits.max_instructions = kMaxInstructions;
  limits.max_wall_s = 10.0;
  limits.memory_limit_bytes = kMemoryLimitBytes;
  limits.what = "the campaign";
  const int status = RunDataChunk(L, limits, file);  // memory and signals too
  if (status != LUA_OK) {
    std::string msg = ToMessage(L, -1);
    if (const auto cut = msg.find("\nstack traceback:"); cut != std::string::npos) msg.resize(cut);
    throw std::invalid_argument("campaign " + msg);
  }
  if (lua_type(L, -1) != LUA_TTABLE) {
    throw std::invalid_argument("campaign " + file + ": must return a table, got " + luaL_typename(L, -1));
  }
  return ToJson(L, -1, "the returned table", 0, file);
}

// ----- Checking the table.

class Fields {
 public:
  Fields(const Json& j, std::string file, std::string where) : j_(j), file_(std::move(file)), where_(std::move(where)) {}

  std::invalid_argument Error(const std::string& key, const std::string& what) const {
    return std::invalid_argument("campaign " + file_ + ": " + Path(key) + " " + what);
  }
  std::string Path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  const Json* Get(const std::string& key) {
    known_.push_back(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string String(const std::string& key, bool required, const std::string& expected) {
    const Json* v = Get(key);
    if (v == nullptr) {
      if (required) throw Error(key, "is missing (expected " + expected + ")");
      return {};
    }
    if (!v->is_string() || v->get<std::string>().empty()) throw Error(key, "must be " + expected + ", got " + Shown(*v));
    return v->get<std::string>();
  }
  void Finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw Error(it.key(), "is not a campaign field (known here: " + list + ")");
    }
  }

 private:
  const Json& j_;
  std::string file_, where_;
  std::vector<std::string> known_;
};

std::uint64_t WholeNumber(const Json& v, const std::invalid_argument& error) {
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.get<std::int64_t>());
  if (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() < 9e18 && std::floor(v.get<double>()) == v.get<double>()) {
    return static_cast<std::uint64_t>(v.get<double>());
  }
  throw error;
}

ParamValue ToParam(const Json& v, const std::invalid_argument& error) {
  if (v.is_number()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw error;
    return d;
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>();
  throw error;
}

// A parameter path as the scenario schema spells it: names joined by dots.
void CheckPath(const std::string& path, const std::string& file, const std::string& entry) {
  bool ok = !path.empty() && path.front() != '.' && path.back() != '.' && path.find("..") == std::string::npos;
  for (char ch : path) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '.');
  if (!ok || path == "extends" || path == "seed" || path == "name") {
    throw std::invalid_argument("campaign " + file + ": " + entry + " must be a scenario field path such as "
                                "\"orbit.i_deg\" (not extends, seed or name), got \"" + path + "\"");
  }
}

// cases = { { ["control.pivot.mode"] = "pairs", ["control.pivot.lead_s"] = 0 }, {...}, ... }
std::vector<std::vector<std::pair<std::string, ParamValue>>> ReadCases(const Json& cases, const std::string& file) {
  const auto fail = [&](const std::string& what) { return std::invalid_argument("campaign " + file + ": " + what); };
  if (!cases.is_array() || cases.empty()) {
    throw fail("cases must be a non-empty list of tables { [\"path\"] = value, ... }, got " + Shown(cases));
  }
  if (cases.size() > static_cast<std::size_t>(kMaxRuns)) throw fail("cases has more than " + std::to_string(kMaxRuns) + " runs");
  std::vector<std::vector<std::pair<std::string, ParamValue>>> out;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string entry = "cases[" + std::to_string(k + 1) + "]";
    const Json& one = cases[k];
    if (!one.is_object() || one.empty()) throw fail(entry + " must be a non-empty table { [\"path\"] = value }, got " + Shown(one));
    std::vector<std::pair<std::string, ParamValue>> params;
    for (auto it = one.begin(); it != one.end(); ++it) {  // sorted by path
      CheckPath(it.key(), file, entry + "[\"" + it.key() + "\"]");
      params.emplace_back(it.key(), ToParam(*it, fail(entry + "[\"" + it.key() + "\"] must be a number, string or boolean, got " + Shown(*it))));
    }
    out.push_back(std::move(params));
  }
  return out;
}

Distribution ToDistribution(const Json& v, const std::string& file, const std::string& entry) {
  const auto fail = [&](const std::string& what) { return std::invalid_argument("campaign " + file + ": " + entry + " " + what); };
  if (!v.is_object() || !v.contains("distribution")) {
    throw fail("must be normal(mu, sigma), uniform(a, b) or choice{...}, got " + Shown(v));
  }
  Distribution d;
  const std::string kind = v.at("distribution").is_string() ? v.at("distribution").get<std::string>() : "";
  if (kind == "choice") {
    d.kind = Distribution::Kind::kChoice;
    const Json& values = v.contains("values") ? v.at("values") : Json();
    if (!values.is_array() || values.empty()) throw fail("choice{...} must list at least one value");
    for (const Json& c : values) d.choices.push_back(ToParam(c, fail("choice values must be numbers, strings or booleans")));
    return d;
  }
  if (kind != "normal" && kind != "uniform") throw fail("has an unknown distribution " + Shown(v.at("distribution")));
  d.kind = kind == "normal" ? Distribution::Kind::kNormal : Distribution::Kind::kUniform;
  const Json& args = v.contains("args") ? v.at("args") : Json();
  if (!args.is_array() || args.size() != 2 || !args[0].is_number() || !args[1].is_number()) {
    throw fail(kind + " needs two numbers");
  }
  d.a = args[0].get<double>();
  d.b = args[1].get<double>();
  if (!std::isfinite(d.a) || !std::isfinite(d.b)) throw fail(kind + " arguments must be finite");
  if (d.kind == Distribution::Kind::kNormal && d.b < 0.0) {
    throw fail("normal(mu, sigma): sigma must be >= 0, got " + Number(d.b));
  }
  if (d.kind == Distribution::Kind::kUniform && !(d.b >= d.a)) {
    throw fail("uniform(a, b): b must be >= a, got a = " + Number(d.a) + ", b = " + Number(d.b));
  }
  return d;
}

// A file named relative to the campaign, else as the rest of tiltops finds it.
std::string ResolveNear(const std::string& name, const fs::path& dir, bool scenario) {
  std::error_code ec;
  for (const fs::path& p : {dir / name, dir / (name + ".lua")}) {
    if (!fs::path(name).is_absolute() && fs::is_regular_file(p, ec)) return fs::absolute(p).lexically_normal().string();
  }
  if (scenario) return fs::absolute(ResolveScenarioPath(name)).lexically_normal().string();
  for (const fs::path& p : {fs::path(name), fs::path(ProceduresDir()) / name}) {
    if (fs::is_regular_file(p, ec)) return fs::absolute(p).lexically_normal().string();
  }
  throw std::invalid_argument("procedure " + name + ": no such file (looked in " + dir.string() + ", " + ProceduresDir() + ")");
}

Campaign Parse(const Json& root, const std::string& file, const fs::path& dir) {
  Campaign c;
  c.file = file;
  Fields top(root, file, "");
  const auto error = [&](const std::string& what) { return std::invalid_argument("campaign " + file + ": " + what); };
  c.name = top.String("name", false, "a string");
  if (c.name.empty()) c.name = fs::path(file).stem().string();
  c.description = top.String("description", false, "a string");
  try {
    c.scenario = ResolveNear(top.String("scenario", true, "a scenario name or path"), dir, true);
    const std::string proc = top.String("procedure", false, "a procedure file");
    if (!proc.empty()) c.procedure = ResolveNear(proc, dir, false);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("campaign ", 0) == 0) throw;
    throw error(e.what());
  }
  if (const Json* d = top.Get("duration")) {
    if (d->is_number()) {
      c.duration = Number(d->get<double>());
    } else if (d->is_string()) {
      c.duration = d->get<std::string>();
    }
    try {
      if (ParseDuration(c.duration) <= 0.0) throw std::invalid_argument("it must be > 0");
    } catch (const std::invalid_argument& e) {
      throw top.Error("duration", std::string("must be a duration such as \"6h\" or \"3d\": ") + e.what());
    }
  }
  if (const Json* t = top.Get("timeout")) {
    try {
      if (t->is_number()) {  // seconds: the text form's range (util::TryCheckDuration)
        std::string why;
        const auto s = util::TryCheckDuration(t->get<double>(), why);
        if (!s) throw std::invalid_argument(why);
        c.timeout_s = *s;
      } else {
        c.timeout_s = ParseDuration(t->is_string() ? t->get<std::string>() : "");
      }
    } catch (const std::invalid_argument& e) {
      throw top.Error("timeout", std::string("must be a duration such as \"10m\": ") + e.what());
    }
    if (!(c.timeout_s > 0.0) || !std::isfinite(c.timeout_s)) throw top.Error("timeout", "must be finite and > 0");
  }
  if (const Json* t = top.Get("telemetry_every")) {
    if (!t->is_string()) throw top.Error("telemetry_every", "must be a duration such as \"1m\", or \"frame\" for every frame");
    c.telemetry_every = t->get<std::string>();
    if (c.telemetry_every == "frame") {
      c.telemetry_every.clear();
    } else {
      try {
        if (!(ParseDuration(c.telemetry_every) > 0.0)) throw std::invalid_argument("it must be > 0");
      } catch (const std::invalid_argument& e) {
        throw top.Error("telemetry_every", std::string("must be a duration such as \"1m\", or \"frame\": ") + e.what());
      }
    }
  }
  if (const Json* j = top.Get("journal")) {
    if (!j->is_boolean()) throw top.Error("journal", "must be true or false");
    c.journal = j->get<bool>();
  }
  if (const Json* a = top.Get("answers")) {
    if (!a->is_object()) throw top.Error("answers", "must be a table of NAME = value");
    for (auto it = a->begin(); it != a->end(); ++it) {
      c.answers.emplace_back(it.key(), ToText(ToParam(*it, top.Error("answers." + it.key(), "must be a number, string or boolean"))));
    }
  }
  const auto string_list = [&](const std::string& key, bool required) {
    std::vector<std::string> out;
    const Json* m = top.Get(key);
    if (m == nullptr) {
      if (required) throw top.Error(key, "is missing (expected a list of summary.json paths such as \"tracking.yaw.max_deg\")");
      return out;
    }
    if (!m->is_array() || (required && m->empty())) throw top.Error(key, "must be a non-empty list of strings");
    for (const Json& s : *m) {
      if (!s.is_string() || s.get<std::string>().empty()) throw top.Error(key, "must list strings, got " + Shown(s));
      out.push_back(s.get<std::string>());
    }
    return out;
  };
  c.metrics = string_list("metrics", true);
  c.bands = string_list("bands", false);
  if (const Json* cons = top.Get("consistency")) {
    if (!cons->is_array()) throw top.Error("consistency", "must be a list of { error = PATH, sigma = PATH }");
    for (const Json& e : *cons) {
      if (!e.is_object() || !e.contains("error") || !e.contains("sigma") || !e["error"].is_string() || !e["sigma"].is_string() || e.size() != 2) {
        throw top.Error("consistency", "entries must be { error = PATH, sigma = PATH }, got " + Shown(e));
      }
      c.consistency.push_back({e["error"].get<std::string>(), e["sigma"].get<std::string>()});
    }
  }
  if (const Json* s = top.Get("slurm")) {
    if (!s->is_object()) throw top.Error("slurm", "must be a table { partition, time, mem, options }");
    Fields f(*s, file, "slurm");
    c.slurm.partition = f.String("partition", false, "a string");
    c.slurm.time = f.String("time", false, "a Slurm time limit such as \"00:30:00\"");
    c.slurm.mem = f.String("mem", false, "a memory size such as \"1G\"");
    if (const Json* o = f.Get("options")) {
      if (!o->is_array()) throw f.Error("options", "must be a list of sbatch options");
      for (const Json& x : *o) {
        if (!x.is_string()) throw f.Error("options", "must list strings, got " + Shown(x));
        c.slurm.extra.push_back(x.get<std::string>());
      }
    }
    f.Finish();
    try {
      (void)SbatchOptions("/", c.name, c.slurm);  // refused here, before any run, as at submission
    } catch (const std::invalid_argument& e) {
      throw error(e.what());
    }
  }

  const Json* sweep = top.Get("sweep");
  const Json* mc = top.Get("monte_carlo");
  const Json* cases = top.Get("cases");
  if ((sweep != nullptr) + (mc != nullptr) + (cases != nullptr) != 1) {
    throw error("needs exactly one of sweep = {...}, cases = {...} or monte_carlo = {...}");
  }
  if (const Json* seed = top.Get("seed")) {
    c.has_seed = true;
    c.seed = WholeNumber(*seed, top.Error("seed", "must be an integer >= 0, got " + Shown(*seed)));
  }
  if (cases != nullptr) {
    c.cases = ReadCases(*cases, file);
  } else if (sweep != nullptr) {
    if (!sweep->is_object() || sweep->empty()) throw error("sweep must name at least one field: { [\"orbit.i_deg\"] = {0.5, 1, 2} }");
    long total = 1;
    for (auto it = sweep->begin(); it != sweep->end(); ++it) {  // nlohmann objects iterate sorted
      const std::string entry = "sweep[\"" + it.key() + "\"]";
      CheckPath(it.key(), file, entry);
      if (!it->is_array() || it->empty()) throw error(entry + " must be a non-empty list of values, got " + Shown(*it));
      std::vector<ParamValue> values;
      for (const Json& v : *it) values.push_back(ToParam(v, error(entry + " values must be numbers, strings or booleans, got " + Shown(v))));
      total *= static_cast<long>(values.size());
      if (total > kMaxRuns) throw error("sweep has more than " + std::to_string(kMaxRuns) + " runs");
      c.sweep.emplace_back(it.key(), std::move(values));
    }
  } else {
    if (c.has_seed) throw top.Error("seed", "belongs to sweeps; a Monte-Carlo campaign has monte_carlo.seed0");
    c.monte_carlo = true;
    if (!mc->is_object()) throw error("monte_carlo must be a table { runs = N, seed0 = S, vary = {...} }");
    Fields f(*mc, file, "monte_carlo");
    const Json* runs = f.Get("runs");
    if (runs == nullptr) throw f.Error("runs", "is missing (expected the number of runs)");
    const std::uint64_t n = WholeNumber(*runs, f.Error("runs", "must be an integer >= 1, got " + Shown(*runs)));
    if (n < 1 || n > static_cast<std::uint64_t>(kMaxRuns)) throw f.Error("runs", "must be in [1, " + std::to_string(kMaxRuns) + "], got " + Shown(*runs));
    c.runs = static_cast<int>(n);
    if (const Json* s0 = f.Get("seed0")) c.seed0 = WholeNumber(*s0, f.Error("seed0", "must be an integer >= 0, got " + Shown(*s0)));
    if (const Json* vary = f.Get("vary")) {
      if (!(vary->is_object() || (vary->is_array() && vary->empty()))) throw f.Error("vary", "must be a table { [\"path\"] = normal(mu, sigma), ... }");
      for (auto it = vary->begin(); vary->is_object() && it != vary->end(); ++it) {
        const std::string entry = "monte_carlo.vary[\"" + it.key() + "\"]";
        CheckPath(it.key(), file, entry);
        c.vary.emplace_back(it.key(), ToDistribution(*it, file, entry));
      }
    }
    f.Finish();
  }
  top.Finish();
  return c;
}

// ----- Deterministic draws.

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double Uniform01(std::uint64_t& state) { return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53; }

ParamValue Draw(const Distribution& d, std::uint64_t& state) {
  switch (d.kind) {
    case Distribution::Kind::kNormal: {
      const double u1 = 1.0 - Uniform01(state);  // (0, 1]: log is finite
      const double u2 = Uniform01(state);
      return d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    case Distribution::Kind::kUniform: return d.a + (d.b - d.a) * Uniform01(state);
    case Distribution::Kind::kChoice: {
      const auto k = static_cast<std::size_t>(Uniform01(state) * static_cast<double>(d.choices.size()));
      return d.choices[std::min(k, d.choices.size() - 1)];
    }
  }
  return 0.0;
}

// A representative value of a distribution, for checking its path.
ParamValue Typical(const Distribution& d) {
  if (d.kind == Distribution::Kind::kChoice) return d.choices.front();
  return d.kind == Distribution::Kind::kNormal ? d.a : 0.5 * (d.a + d.b);
}

std::string ReadText(const std::string& path) {
  return util::ReadInputFile(path, util::input::kCampaign);  // issue 26: the one reader
}

std::string ParamsText(const std::vector<std::pair<std::string, ParamValue>>& params) {
  std::string out;
  for (const auto& [p, v] : params) {
    out += (out.empty() ? "" : ", ") + p + " = " +
           (std::holds_alternative<std::string>(v) ? "\"" + ToText(v) + "\"" : ToText(v));
  }
  return out;
}

}  // namespace

Campaign LoadCampaignFile(const std::string& path) {
  return Parse(Evaluate(ReadText(path), path), path, fs::absolute(path).parent_path());
}

Campaign LoadCampaignString(const std::string& source, const std::string& name) {
  const fs::path parent = fs::path(name).parent_path();
  return Parse(Evaluate(source, name), name, parent.empty() ? fs::current_path() : fs::absolute(parent));
}

std::vector<std::string> ParameterPaths(const Campaign& c) {
  std::vector<std::string> out;
  if (c.monte_carlo) {
    for (const auto& [p, d] : c.vary) out.push_back(p);
  } else if (!c.cases.empty()) {
    std::set<std::string> paths;  // the union, sorted; a case without one keeps the scenario's value
    for (const auto& one : c.cases) {
      for (const auto& [p, v] : one) paths.insert(p);
    }
    out.assign(paths.begin(), paths.end());
  } else {
    for (const auto& [p, v] : c.sweep) out.push_back(p);
  }
  return out;
}

std::vector<RunSpec> ExpandRuns(const Campaign& c) {
  std::vector<RunSpec> runs;
  const auto width = [](long n) { return std::max<std::size_t>(4, std::to_string(n - 1).size()); };
  const auto make_id = [&](int k, long n) {
    std::string s = std::to_string(k);
    return std::string(width(n) - s.size(), '0') + s;
  };
  if (c.monte_carlo) {
    for (int k = 0; k < c.runs; ++k) {
      RunSpec r;
      r.index = k;
      r.id = make_id(k, c.runs);
      r.has_seed = true;
      r.seed = c.seed0 + static_cast<std::uint64_t>(k);
      std::uint64_t state = r.seed * 0xD1B54A32D192ED03ULL ^ 0x7469'6c74'6f70'73ULL;  // "tiltops"
      for (const auto& [path, d] : c.vary) r.params.emplace_back(path, Draw(d, state));
      runs.push_back(std::move(r));
    }
    return runs;
  }
  // A sweep's or a case list's run k of n: the campaign's seed, if it has one.
  const auto listed_run = [&](long k, long n) {
    RunSpec r;
    r.index = static_cast<int>(k);
    r.id = make_id(static_cast<int>(k), n);
    r.has_seed = c.has_seed;
    r.seed = c.seed;
    return r;
  };
  if (!c.cases.empty()) {
    const long n = static_cast<long>(c.cases.size());
    for (long k = 0; k < n; ++k) {
      RunSpec r = listed_run(k, n);
      r.params = c.cases[static_cast<std::size_t>(k)];
      runs.push_back(std::move(r));
    }
    return runs;
  }
  long total = 1;
  for (const auto& [p, v] : c.sweep) total *= static_cast<long>(v.size());
  for (long k = 0; k < total; ++k) {
    RunSpec r = listed_run(k, total);
    long rest = k;
    std::vector<std::size_t> digit(c.sweep.size());
    for (std::size_t a = c.sweep.size(); a-- > 0;) {  // the last axis varies fastest
      const long n = static_cast<long>(c.sweep[a].second.size());
      digit[a] = static_cast<std::size_t>(rest % n);
      rest /= n;
    }
    for (std::size_t a = 0; a < c.sweep.size(); ++a) r.params.emplace_back(c.sweep[a].first, c.sweep[a].second[digit[a]]);
    runs.push_back(std::move(r));
  }
  return runs;
}

void ValidateCampaign(const Campaign& c, const std::vector<RunSpec>& runs) {
  const auto load = [&](const RunSpec& r, const std::string& entry) {
    try {
      LoadScenarioString(DerivedScenarioSource(c, r), "runs/" + r.id + "/scenario.lua");
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("campaign " + c.file + ": " + entry + ": " + e.what());
    }
  };
  // One path at a time first: the message then names the entry that is wrong.
  RunSpec probe;
  probe.id = "check";
  for (const auto& [path, values] : c.sweep) {
    probe.params = {{path, values.front()}};
    load(probe, "sweep[\"" + path + "\"]");
  }
  for (const auto& [path, d] : c.vary) {
    probe.params = {{path, Typical(d)}};
    load(probe, "monte_carlo.vary[\"" + path + "\"]");
  }
  // A case's values belong together (an interval and the lead it allows): each case whole.
  for (std::size_t k = 0; k < c.cases.size(); ++k) {
    probe.params = c.cases[k];
    load(probe, "cases[" + std::to_string(k + 1) + "] (" + ParamsText(probe.params) + ")");
  }
  if (c.sweep.empty() && c.vary.empty() && c.cases.empty()) load(probe, "scenario");
  for (const RunSpec& r : runs) load(r, "run " + r.id + " (" + ParamsText(r.params) + ")");
}

}  // namespace tiltops::campaign
