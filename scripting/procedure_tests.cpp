// `tiltops test` (procedure tests run headless; `tiltops check` is procedure_check.cpp).
//
// A test is a procedure whose first statement is its header:
//   test { scenario = "koreasat_i2", duration = "6h", seed = 1, operator = "override_hold.txt",
//          instructor = true, expect = "pass" | "fail" | "error", expect_error = "text", ... }
// The header is read by running the file in a scratch sandbox in which `test` is the only
// name: it records the table and stops the chunk. In a real run `test` does nothing.
#include <lua.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/event_log.hpp"
#include "persistence/recorder.hpp"
#include "control/session.hpp"
#include "control/telemetry_history.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/lua_util.hpp"
#include "scripting/sandbox.hpp"
#include "scripting/procedure_api.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/source_file.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "util/input_file.hpp"
#include "util/names.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

// --------------------------------------------------------------------------- test headers

struct TestSpec {
  std::string file, name, dir;
  std::string description;
  std::string procedure;         // path (default: the test file)
  std::string procedure_source;  // inline procedure text
  std::string scenario;          // name or path
  std::string scenario_source;   // an inline scenario table, as Lua source
  std::string duration = "1d";
  std::optional<std::uint64_t> seed;
  std::string operator_file, operator_lines;
  std::vector<std::pair<std::string, std::string>> answers;
  bool instructor = false;
  std::string expect = "pass";
  std::vector<std::string> expect_error;  // substrings of the outcome message
  int expect_passed = -1, expect_failed = -1;
  std::vector<std::string> expect_events;
  std::string expect_state;
  int instruction_limit = 0;
};

const char kHeaderSentinel[] = "\x01tiltops test header\x01";
const char kHeaderKey = 0;

int CaptureHeader(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_pushvalue(L, 1);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kHeaderKey);
  lua_pushstring(L, kHeaderSentinel);
  return lua_error(L);
}

// The strict globals' handler of a test header: (globals, key) -> the message.
int HeaderUndefined(lua_State* L) {
  lua_pushfstring(L, "the test header test{...} must be the file's first statement (reading '%s' before it)",
                  lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : "?");
  return 1;
}

// Lua source for a plain data table (an inline scenario), keys sorted: deterministic.
std::string Serialize(lua_State* L, int idx, int depth) {
  if (depth > 16) throw std::invalid_argument("inline scenario nested too deeply");
  idx = lua_absindex(L, idx);
  std::map<std::string, std::string> fields;
  std::map<lua_Integer, std::string> items;
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    std::string value;
    switch (lua_type(L, -1)) {
      case LUA_TNUMBER: {
        std::string buf;
        if (lua_isinteger(L, -1)) {
          buf = fmt::format("{}", static_cast<long long>(lua_tointeger(L, -1)));
        } else {
          buf = fmt::format("{:.17g}", lua_tonumber(L, -1));
        }
        value = buf;
        break;
      }
      case LUA_TBOOLEAN: value = lua_toboolean(L, -1) ? "true" : "false"; break;
      case LUA_TSTRING: {
        size_t len = 0;
        const char* s = lua_tolstring(L, -1, &len);
        value = "\"";
        for (size_t k = 0; k < len; ++k) {
          const unsigned char ch = static_cast<unsigned char>(s[k]);
          if (ch == '"' || ch == '\\') {
            value += '\\';
            value += static_cast<char>(ch);
          } else if (ch < 32) {
            std::string esc;
            esc = fmt::format("\\{:03}", ch);
            value += esc;
          } else {
            value += static_cast<char>(ch);
          }
        }
        value += "\"";
        break;
      }
      case LUA_TTABLE: value = Serialize(L, -1, depth + 1); break;
      default: throw std::invalid_argument(std::string("inline scenario: a ") + luaL_typename(L, -1) + " value is not data");
    }
    if (lua_type(L, -2) == LUA_TSTRING) {
      fields[lua_tostring(L, -2)] = value;
    } else if (lua_isinteger(L, -2)) {
      items[lua_tointeger(L, -2)] = value;
    } else {
      throw std::invalid_argument("inline scenario: keys must be names or list indices");
    }
    lua_pop(L, 1);
  }
  std::string out = "{";
  for (const auto& [k, v] : items) out += v + ", ";
  for (const auto& [k, v] : fields) out += k + " = " + v + ", ";
  return out + "}";
}

// Reads the header of a test file (throws std::invalid_argument "file: ..." when there is none).
TestSpec ReadTestSpec(const std::string& file) {
  TestSpec spec;
  spec.file = file;
  spec.name = fs::path(file).stem().string();
  spec.dir = fs::path(file).parent_path().string();
  if (spec.dir.empty()) spec.dir = ".";
  const std::string source = ReadSourceFile(file);
  LuaStatePtr state = NewLuaState(64u << 20);
  lua_State* L = state.get();
  OpenSandboxLibs(L);
  RunLimits limits;
  limits.max_instructions = 1'000'000;
  limits.what = "test header";
  std::string error;
  if (LoadText(L, source, "@" + file) != LUA_OK) {
    error = ToMessage(L, -1);
    throw std::invalid_argument(error);
  }
  // stack: [chunk]; its _ENV: { test = CaptureHeader, string, math, table } and nothing else.
  lua_createtable(L, 0, 4);
  lua_pushcfunction(L, CaptureHeader);
  lua_setfield(L, -2, "test");
  for (const char* lib : {"string", "math", "table"}) {
    lua_getglobal(L, lib);
    lua_setfield(L, -2, lib);
  }
  MakeStrictGlobals(L, -1, HeaderUndefined, "test header");
  PushStrictEnv(L, -1, /*guard_globals=*/false);  // stack: [chunk, globals, env]
  lua_remove(L, -2);
  lua_setupvalue(L, -2, 1);  // stack: [chunk]
  ArmLimits(L, &limits);
  const int status = ProtectedCall(L, 0, 0);
  DisarmLimits(L);
  const std::string message = status == LUA_OK ? std::string() : ToMessage(L, -1);
  if (message.find(kHeaderSentinel) == std::string::npos) {
    throw std::invalid_argument(file + ": not a test: its first statement must be test{...} (" +
                                (status == LUA_OK ? std::string("it has none") : message.substr(0, message.find('\n'))) +
                                ")");
  }
  lua_settop(L, 0);
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kHeaderKey);  // stack: [header]
  const int h = lua_gettop(L);
  auto where = [&](const std::string& field) { return file + ": test." + field + ": "; };
  auto str = [&](const char* field) {
    if (lua_type(L, -1) != LUA_TSTRING) throw std::invalid_argument(where(field) + "must be a string");
    return std::string(lua_tostring(L, -1));
  };
  lua_pushnil(L);
  while (lua_next(L, h) != 0) {  // stack: [header, key, value]
    if (lua_type(L, -2) != LUA_TSTRING) throw std::invalid_argument(file + ": test{...} keys must be names");
    const std::string key = lua_tostring(L, -2);
    const int type = lua_type(L, -1);
    if (key == "name") {
      spec.name = str("name");
    } else if (key == "description") {
      spec.description = str("description");
    } else if (key == "procedure") {
      spec.procedure = str("procedure");
    } else if (key == "procedure_source") {
      spec.procedure_source = str("procedure_source");
    } else if (key == "scenario") {
      if (type == LUA_TTABLE) {
        spec.scenario_source = "return " + Serialize(L, -1, 0);
      } else {
        spec.scenario = str("scenario");
      }
    } else if (key == "duration") {
      if (type == LUA_TNUMBER) {
        std::string buf;
        buf = fmt::format("{:.17g}", lua_tonumber(L, -1));
        spec.duration = buf;
      } else {
        spec.duration = str("duration");
      }
    } else if (key == "seed") {
      if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 0) throw std::invalid_argument(where(key) + "must be a whole number >= 0");
      spec.seed = static_cast<std::uint64_t>(lua_tointeger(L, -1));
    } else if (key == "operator") {
      spec.operator_file = str("operator");
    } else if (key == "operator_lines") {
      spec.operator_lines = str("operator_lines");
    } else if (key == "answers") {
      if (type != LUA_TTABLE) throw std::invalid_argument(where(key) + "must be a table of KEY = VALUE");
      std::map<std::string, std::string> sorted;
      lua_pushnil(L);
      while (lua_next(L, -2) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) throw std::invalid_argument(where(key) + "keys must be names");
        std::string v;
        if (lua_type(L, -1) == LUA_TBOOLEAN) {
          v = lua_toboolean(L, -1) ? "yes" : "no";
        } else if (lua_type(L, -1) == LUA_TNUMBER || lua_type(L, -1) == LUA_TSTRING) {
          lua_pushvalue(L, -1);
          v = lua_tostring(L, -1);  // converts the copy
          lua_pop(L, 1);
        } else {
          throw std::invalid_argument(where(key) + "values must be strings, numbers or booleans");
        }
        sorted[lua_tostring(L, -2)] = v;
        lua_pop(L, 1);
      }
      spec.answers.assign(sorted.begin(), sorted.end());
    } else if (key == "instructor") {
      if (type != LUA_TBOOLEAN) throw std::invalid_argument(where(key) + "must be true or false");
      spec.instructor = lua_toboolean(L, -1) != 0;
    } else if (key == "expect") {
      spec.expect = str("expect");
      if (spec.expect != "pass" && spec.expect != "fail" && spec.expect != "error") {
        throw std::invalid_argument(where(key) + "must be \"pass\", \"fail\" or \"error\"");
      }
    } else if (key == "expect_error") {
      if (type == LUA_TTABLE) {
        for (lua_Integer k = 1; lua_rawgeti(L, -1, k) == LUA_TSTRING; ++k) {
          spec.expect_error.push_back(lua_tostring(L, -1));
          lua_pop(L, 1);
        }
        lua_pop(L, 1);
      } else {
        spec.expect_error.push_back(str("expect_error"));
      }
    } else if (key == "expect_checks") {
      if (type != LUA_TTABLE) throw std::invalid_argument(where(key) + "must be {passed = N, failed = N}");
      if (lua_getfield(L, -1, "passed") == LUA_TNUMBER) spec.expect_passed = static_cast<int>(lua_tointeger(L, -1));
      lua_pop(L, 1);
      if (lua_getfield(L, -1, "failed") == LUA_TNUMBER) spec.expect_failed = static_cast<int>(lua_tointeger(L, -1));
      lua_pop(L, 1);
    } else if (key == "expect_events") {
      if (type != LUA_TTABLE) throw std::invalid_argument(where(key) + "must be a list of texts");
      for (lua_Integer k = 1; lua_rawgeti(L, -1, k) == LUA_TSTRING; ++k) {
        spec.expect_events.push_back(lua_tostring(L, -1));
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
    } else if (key == "expect_state") {
      spec.expect_state = str("expect_state");
    } else if (key == "instruction_limit") {
      if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1000) throw std::invalid_argument(where(key) + "must be a whole number >= 1000");
      spec.instruction_limit = static_cast<int>(std::min<lua_Integer>(lua_tointeger(L, -1), 1'000'000'000));
    } else {
      throw std::invalid_argument(file + ": unknown test header field '" + key +
                                  "' (name, description, procedure, procedure_source, scenario, duration, seed, operator, "
                                  "operator_lines, answers, instructor, expect, expect_error, expect_checks, "
                                  "expect_events, expect_state, instruction_limit)");
    }
    lua_pop(L, 1);
  }
  return spec;
}

std::string Resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(dir) / p).lexically_normal().string();
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 32 && c != '\n' && c != '\t') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

struct TestResult {
  std::string name, file;
  bool passed = false;
  double wall_s = 0.0, sim_s = 0.0;
  std::string failure;  // why it failed
  std::string detail;   // the run's log
};

TestResult RunOneTest(const std::string& file, const fs::path& work) {
  TestResult res;
  res.file = file;
  res.name = fs::path(file).stem().string();
  const auto wall0 = std::chrono::steady_clock::now();
  try {
    const TestSpec spec = ReadTestSpec(file);
    // issue 26: the name is a folder and file names under `work` (removed first): plain only
    util::CheckPlainName(spec.name, "test " + file + ": name");
    res.name = spec.name;
    RunOptions o;
    const fs::path out_dir = work / spec.name;
    fs::remove_all(out_dir);
    fs::create_directories(out_dir);
    o.out_dir = out_dir.string();
    if (!spec.procedure_source.empty()) {
      const fs::path p = work / (spec.name + ".lua");
      std::ofstream(p) << spec.procedure_source;
      o.procedure_path = p.string();
    } else {
      o.procedure_path = spec.procedure.empty() ? file : Resolve(spec.dir, spec.procedure);
    }
    if (!spec.scenario_source.empty()) {
      o.scenario_source = spec.scenario_source;
      o.scenario_name = spec.name + "_scenario";
    } else if (!spec.scenario.empty()) {
      const std::string local = Resolve(spec.dir, spec.scenario);
      o.scenario_path = fs::is_regular_file(local) ? local : ResolveScenarioPath(spec.scenario);
    }
    o.duration_s = ParseDuration(spec.duration);
    o.seed = spec.seed;
    if (!spec.operator_lines.empty()) {
      const fs::path p = work / (spec.name + ".operator.txt");
      std::ofstream(p) << spec.operator_lines;
      o.operator_path = p.string();
    } else if (!spec.operator_file.empty()) {
      o.operator_path = Resolve(spec.dir, spec.operator_file);
    }
    o.answers = spec.answers;
    o.instructor = spec.instructor;
    o.stop_when_done = true;
    o.instruction_limit = spec.instruction_limit;
    std::vector<std::string> missing_events = spec.expect_events;
    o.on_event = [&](const control::Event& e) {
      if (missing_events.empty()) return;
      const std::string line = e.source + ": " + e.text;
      std::erase_if(missing_events, [&](const std::string& want) { return line.find(want) != std::string::npos; });
    };
    std::ostringstream log;
    const RunOutcome r = RunHeadless(o, log);
    res.sim_s = r.sim_s;
    res.detail = log.str();
    const int want = spec.expect == "pass" ? 0 : spec.expect == "fail" ? 1 : 2;
    std::vector<std::string> why;
    if (r.exit_code != want) {
      why.push_back("expected " + spec.expect + " (exit " + std::to_string(want) + "), got exit " +
                    std::to_string(r.exit_code) + ": " + r.message);
    }
    const std::string haystack = r.message + "\n" + r.procedure_error + "\n" + res.detail;
    for (const std::string& e : spec.expect_error) {
      if (haystack.find(e) == std::string::npos) why.push_back("expected an error with '" + e + "', got: " + r.message);
    }
    if (spec.expect_passed >= 0 && r.checks_passed != spec.expect_passed) {
      why.push_back("expected " + std::to_string(spec.expect_passed) + " passed check(s), got " + std::to_string(r.checks_passed));
    }
    if (spec.expect_failed >= 0 && r.checks_failed != spec.expect_failed) {
      why.push_back("expected " + std::to_string(spec.expect_failed) + " failed check(s), got " + std::to_string(r.checks_failed));
    }
    for (const std::string& e : missing_events) why.push_back("expected an event with '" + e + "'");
    if (!spec.expect_state.empty() && r.procedure_state != spec.expect_state) {
      why.push_back("expected the procedure " + spec.expect_state + ", got " + r.procedure_state);
    }
    res.passed = why.empty();
    for (const std::string& w : why) res.failure += (res.failure.empty() ? "" : "; ") + w;
  } catch (const std::exception& e) {
    res.passed = false;
    res.failure = e.what();
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

std::string Simulated(double s) {
  std::string buf;
  if (s >= 86400.0) {
    buf = fmt::format("{:.2f} d", s / 86400.0);
  } else if (s >= 3600.0) {
    buf = fmt::format("{:.1f} h", s / 3600.0);
  } else {
    buf = fmt::format("{:.0f} s", s);
  }
  return buf;
}

}  // namespace

int RunProcedureTests(const std::vector<std::string>& paths, const std::string& junit_path, std::ostream& out) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> in_dir;
      for (const fs::directory_entry& e : fs::directory_iterator(p)) {
        if (e.is_regular_file() && e.path().extension() == ".lua") in_dir.push_back(e.path().string());
      }
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::exists(p, ec)) {
      try {  // issue 26: a test file that is no file (a FIFO, a device, too large, a NUL) is bad input
        (void)util::ReadInputFile(p, util::input::kProcedure);
      } catch (const std::invalid_argument& e) {
        out << "tiltops test: " << e.what() << "\n";
        return 2;
      }
      files.push_back(p);
    } else {
      out << "tiltops test: " << p << ": no such file or folder\n";
      return 2;
    }
  }
  if (files.empty()) {
    out << "tiltops test: no tests (*.lua) found\n";
    return 2;
  }
  const fs::path work = fs::temp_directory_path() / ("tiltops-tests-" + std::to_string(getpid()));
  fs::create_directories(work);
  std::vector<TestResult> results;
  int passed = 0, failed = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (const std::string& f : files) {
    TestResult r = RunOneTest(f, work);
    std::string line;
    line = fmt::format("{:<4} {:<32} {:6.2f} s  ({} simulated)", r.passed ? "PASS" : "FAIL", r.name.c_str(),
                  r.wall_s, Simulated(r.sim_s).c_str());
    out << line;
    if (!r.passed) out << "\n     " << r.failure;
    out << "\n" << std::flush;
    (r.passed ? passed : failed) += 1;
    results.push_back(std::move(r));
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!junit_path.empty()) {
    std::ofstream x(junit_path);
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x << "<testsuites tests=\"" << results.size() << "\" failures=\"" << failed << "\" time=\"" << total << "\">\n";
    x << "  <testsuite name=\"procedures\" tests=\"" << results.size() << "\" failures=\"" << failed
      << "\" errors=\"0\" time=\"" << total << "\">\n";
    for (const TestResult& r : results) {
      x << "    <testcase classname=\"procedures\" name=\"" << XmlEscape(r.name) << "\" file=\"" << XmlEscape(r.file)
        << "\" time=\"" << r.wall_s << "\"";
      if (r.passed) {
        x << "/>\n";
      } else {
        x << ">\n      <failure message=\"" << XmlEscape(r.failure) << "\">" << XmlEscape(r.detail) << "</failure>\n"
          << "    </testcase>\n";
      }
    }
    x << "  </testsuite>\n</testsuites>\n";
    if (!x) out << "tiltops test: cannot write " << junit_path << "\n";
  }
  if (failed == 0) {
    std::error_code ec;
    fs::remove_all(work, ec);
  } else {
    out << "run folders of the tests: " << work.string() << "\n";
  }
  out << passed << " passed, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace tiltops::scripting
