// Issue 26, campaigns: what a campaign writes for other programs (the derived scenario.lua,
// the sbatch arguments) holds any value only as a literal, and what it reads back (the
// manifest, run.json, summary.json) is checked field by field, naming file and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <lua.hpp>
#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"
#include "campaign/campaign_file.hpp"
#include "campaign/campaign_inputs.hpp"
#include "campaign/campaign_json.hpp"
#include "campaign/campaign_runner.hpp"
#include "campaign/campaign_slurm.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::campaign {
namespace {

using namespace scripting;  // the scenarios campaign files name

namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path Scratch() {
  const fs::path p = testing::ProcessScratch("tiltops-campaign-hostile");
  fs::create_directories(p);
  return p;
}

// Lua's own reading of `return <source>` in a state with no library at all: nothing in a
// literal can call anything. Returns the value left on the stack of L.
struct Lua {
  lua_State* L = luaL_newstate();
  ~Lua() { lua_close(L); }
  void Eval(const std::string& chunk) {
    ASSERT_EQ(luaL_loadbufferx(L, chunk.data(), chunk.size(), "=literal", "t"), LUA_OK) << chunk << ": " << lua_tostring(L, -1);
    ASSERT_EQ(lua_pcall(L, 0, 1, 0), LUA_OK) << chunk << ": " << lua_tostring(L, -1);
  }
  std::string String(int idx) {
    std::size_t n = 0;
    const char* s = lua_tolstring(L, idx, &n);
    return s == nullptr ? "<not a string>" : std::string(s, n);
  }
};

const std::vector<std::string> kHostileStrings = {
    "]]", "]=]", "[[", "a\"b", "a'b", "back\\slash\\", "line\nbreak", "cr\rlf\r\n", std::string("nul\0byte", 8),
    std::string("\0", 1), "\x01\x1f\x7f", "\\0\\n", "\"); os.execute('touch /tmp/x') --", "end", "φ × 50 ψ",
    "\n}\nreturn {name='injected'}\n--", "%q %s %d", "\\ddd \\255 \\300", std::string(300, 'x')};

TEST(CampaignLuaLiteral, StringsReadBackByteForByte) {
  for (const std::string& v : kHostileStrings) {
    Lua lua;
    lua.Eval("return " + ToLuaLiteral(v));
    EXPECT_EQ(lua.String(-1), v) << ToLuaLiteral(v);
  }
}

TEST(CampaignLuaLiteral, NumbersReadBackExactlyAndNonFiniteIsRefused) {
  const std::vector<double> values = {0.1, -0.0, 0.0, 1.0 / 3.0, 1e300, -1e-300, 5e-324,
                                      std::numeric_limits<double>::max(), 9007199254740993.0, 1e22, 123456789012345678.0, -2.5};
  for (double v : values) {
    Lua lua;
    lua.Eval("return " + ToLuaLiteral(ParamValue(v)));
    const double back = lua_tonumber(lua.L, -1);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << ToLuaLiteral(ParamValue(v)) << " read back as " << back;
  }
  for (double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW((void)ToLuaLiteral(ParamValue(bad)), std::invalid_argument);
  }
  EXPECT_EQ(ToLuaLiteral(ParamValue(true)), "true");
}

TEST(CampaignLuaLiteral, KeysThatAreNotLuaNamesAreBracketed) {
  for (const std::string& k : {std::string("end"), std::string("1x"), std::string("while"), std::string("i_deg")}) {
    Lua lua;
    lua.Eval("return { " + ToLuaKey(k) + " = 7 }");
    lua_getfield(lua.L, -1, k.c_str());
    EXPECT_EQ(lua_tointeger(lua.L, -1), 7) << ToLuaKey(k);
  }
  EXPECT_EQ(ToLuaKey("i_deg"), "i_deg");
}

// The derived scenario.lua of a run whose campaign name and values are hostile: Lua reads
// it as one table whose fields hold exactly those values, and nothing else runs.
TEST(CampaignLuaLiteral, DerivedScenarioHoldsHostileNamesAndValuesAsData) {
  Campaign c = LoadCampaignString("return { scenario = \"koreasat_i2\", metrics = { \"result\" }, "
                                  "sweep = { [\"orbit.i_deg\"] = { 1 } } }", "hostile.lua");
  for (const std::string& name : kHostileStrings) {
    c.name = name;
    RunSpec run;
    run.id = "0000";
    run.params = {{"a.end", ParamValue(name)}, {"a.x", ParamValue(0.1)}, {"b", ParamValue(false)}};
    const std::string source = DerivedScenarioSource(c, run);
    Lua lua;
    lua.Eval(source.substr(source.find("\nreturn {\n")));  // the table alone (after the comment lines)
    lua.Eval(source);  // and the whole file, comments included
    lua_getfield(lua.L, -1, "name");
    EXPECT_EQ(lua.String(-1), name + "-0000");
    lua_pop(lua.L, 1);
    lua_getfield(lua.L, -1, "a");
    lua_getfield(lua.L, -1, "end");
    EXPECT_EQ(lua.String(-1), name);
    lua_pop(lua.L, 2);
    lua_getfield(lua.L, -1, "extends");
    EXPECT_EQ(lua.String(-1), c.scenario);
  }
  // The name the scenario loader sees, loaded for real (one without control characters).
  c.name = "q\"uo`te`s ]] $(x)";
  RunSpec run;
  run.id = "0001";
  run.params = {{"orbit.i_deg", ParamValue(2.5)}};
  EXPECT_EQ(LoadScenarioString(DerivedScenarioSource(c, run), "runs/0001/scenario.lua").name, c.name + "-0001");
}

TEST(CampaignSlurm, OptionsAreArgumentsAndControlCharactersAreRefused) {
  SlurmOptions o;
  o.partition = "ci";
  o.time = "00:05:00";
  o.mem = "1G";
  o.extra = {"--qos=short"};
  const std::vector<std::string> args = SbatchOptions("/data/camp", "incl limit`x`\n#SBATCH --wrap=rm", o);
  EXPECT_EQ(args.front(), "--job-name=tiltops-incl_limit_x___SBATCH_--wrap_rm");
  EXPECT_NE(std::find(args.begin(), args.end(), "--partition=ci"), args.end());
  EXPECT_NE(std::find(args.begin(), args.end(), "--qos=short"), args.end());
  const auto refusal = [](SlurmOptions bad) {
    try {
      (void)SbatchOptions("/data/camp", "c", bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (const std::string& v : {std::string("ci\nhostname"), std::string("a\rb"), std::string("a\0b", 3), std::string("\t")}) {
    SlurmOptions bad = o;
    bad.partition = v;
    EXPECT_NE(refusal(bad).find("slurm partition"), std::string::npos) << refusal(bad);
    bad = o;
    bad.time = v;
    EXPECT_NE(refusal(bad).find("slurm time"), std::string::npos);
    bad = o;
    bad.mem = v;
    EXPECT_NE(refusal(bad).find("slurm mem"), std::string::npos);
    bad = o;
    bad.extra = {"--qos=" + v};
    EXPECT_NE(refusal(bad).find("control character"), std::string::npos);
  }
  for (const std::string& v : {std::string("/tmp/other.sh"), std::string("qos=short"), std::string("--wrap=id"),
                               std::string("--wrap"), std::string("")}) {
    SlurmOptions bad = o;
    bad.extra = {v};
    EXPECT_NE(refusal(bad), "accepted") << v;
  }
  EXPECT_THROW((void)SbatchOptions("/data/a\nb", "c", o), std::invalid_argument);
  // A campaign file's slurm.options are refused when it is loaded, before any run.
  EXPECT_THROW(LoadCampaignString("return { scenario = \"koreasat_i2\", metrics = { \"result\" }, sweep = { "
                                  "[\"orbit.i_deg\"] = { 1 } }, slurm = { options = { \"--qos=a\\nrm -rf /\" } } }",
                                  "s.lua"),
               std::invalid_argument);
}

// A valid manifest of a small campaign, written to DIR/campaign.json.
Json WriteManifest(const fs::path& dir) {
  const Campaign c = LoadCampaignString("return { scenario = \"koreasat_i2\", procedure = \"daily_plan.lua\", "
                                        "metrics = { \"result\" }, sweep = { [\"orbit.i_deg\"] = { 1, 2 } } }",
                                        "m.lua");
  const Json m = MakeManifest(c, ExpandRuns(c));
  fs::create_directories(dir);
  std::ofstream(dir / "campaign.json") << m.dump(2);
  return m;
}

TEST(CampaignManifest, EveryBadFieldIsNamedWithItsFile) {
  const fs::path dir = Scratch() / "manifest";
  const Json good = WriteManifest(dir);
  EXPECT_NO_THROW((void)ReadManifest(dir.string()));
  struct Case {
    std::string pointer;  // JSON pointer to change
    Json value;
    std::string field;    // what the message must name
  };
  const std::vector<Case> cases = {
      {"/runs/0/id", 5, "field runs[0].id: expected a string, got number 5"},
      {"/runs/1/index", "x", "field runs[1].index"},
      {"/runs/1/index", 7, "field runs[1].index: expected its position in the list, 1"},
      {"/runs", Json::array(), "field runs: expected a non-empty list"},
      {"/runs", "none", "field runs: expected a list"},
      {"/runs/0/seed", -3, "field runs[0].seed"},
      {"/runs/0/params", Json::array(), "field runs[0].params: expected an object"},
      {"/runs/0/params/orbit.i_deg", Json::object(), "field runs[0].params.orbit.i_deg"},
      {"/metrics/0", 1, "field metrics[0]"},
      {"/parameters", nullptr, "field parameters: expected a list"},
      {"/kind", "grid", "field kind"},
      {"/timeout_s", "10m", "field timeout_s: expected a finite number"},
      {"/answers", Json::array({Json::array({"a"})}), "field answers[0]"},
      {"/slurm/options", "x", "field slurm.options"},
      {"/consistency", Json::array({Json::object({{"error", 1}})}), "field consistency[0].error"},
      {"/inputs/x", 3, "field inputs.x"},
      {"/name", true, "field name"},
  };
  for (const Case& k : cases) {
    Json m = good;
    m[Json::json_pointer(k.pointer)] = k.value;
    std::ofstream(dir / "campaign.json") << m.dump(2);
    try {
      (void)ReadManifest(dir.string());
      ADD_FAILURE() << k.pointer << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find((dir / "campaign.json").string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(k.field), std::string::npos) << k.pointer << ": " << msg;
    }
  }
  // Whole-file faults: cut, empty, not an object.
  const std::string text = good.dump(2);
  for (const std::string& bad : {text.substr(0, text.size() / 2), std::string(), std::string("[1, 2]")}) {
    std::ofstream(dir / "campaign.json", std::ios::trunc) << bad;
    try {
      (void)ReadManifest(dir.string());
      ADD_FAILURE() << "accepted " << bad.size() << " bytes";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("campaign.json: unreadable"), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir / "campaign.json", std::ios::trunc) << text;
  EXPECT_THROW((void)ResolveRunId(Json{{"runs", Json::array()}}, "0"), std::invalid_argument);
}

TEST(CampaignManifest, RunStateOfAHalfWrittenOrLostSummaryIsUnreadableNeverDone) {
  const fs::path dir = Scratch() / "states";
  const Json m = WriteManifest(dir);
  const fs::path run = dir / "runs" / "0000";
  fs::create_directories(run);
  const Json done = {{"id", "0000"}, {"state", "done"}, {"exit_code", 0}, {"signal", 0}, {"wall_s", 1.0},
                     {"cpu_s", 1.0}, {"started_unix", 1.0}, {"ended_unix", 2.0}, {"result", "pass"}, {"host", "h"}};
  std::ofstream(run / "run.json") << done.dump();
  std::ofstream(run / "summary.json") << R"({"result": "pass", "duration_s": 60})";
  EXPECT_EQ(ReadRunState(dir.string(), "0000").state, "done");
  const std::vector<std::pair<std::string, std::string>> summaries = {
      {R"({"result": "pa)", "unreadable: not complete JSON"},
      {"", "unreadable: empty file"},
      {R"({"result": 1})", "field result: expected a string"},
      {R"({"result": "fail"})", "field result"},
      {"[]", "expected a JSON object"}};
  for (const auto& [text, why] : summaries) {
    std::ofstream(run / "summary.json", std::ios::trunc) << text;
    const CampaignRunState s = ReadRunState(dir.string(), "0000");
    EXPECT_EQ(s.state, "unreadable") << text;
    EXPECT_NE(s.problem.find("summary.json"), std::string::npos) << s.problem;
    EXPECT_NE(s.problem.find(why), std::string::npos) << s.problem;
    EXPECT_TRUE(NeedsRun(s));
  }
  fs::remove(run / "summary.json");
  EXPECT_EQ(ReadRunState(dir.string(), "0000").state, "unreadable");
  std::ofstream(run / "summary.json") << R"({"result": "pass"})";
  for (const std::string& text : {std::string(R"({"state": "done", "exit_code": "0")"), std::string(R"({"state": 3})"),
                                  std::string(R"({"state": "great", "exit_code": 0, "signal": 0})")}) {
    std::ofstream(run / "run.json", std::ios::trunc) << text;
    const CampaignRunState s = ReadRunState(dir.string(), "0000");
    EXPECT_EQ(s.state, "unreadable") << text;
    EXPECT_NE(s.problem.find("run.json"), std::string::npos) << s.problem;
  }
  const CampaignTally t = Tally(dir.string());
  EXPECT_EQ(t.unreadable, 1);
  EXPECT_EQ(t.done, 0);
  EXPECT_EQ(t.missing, 1);
}

TEST(CampaignInputs, TheScenarioChainOrbitFilesProcedureAndLibrariesAreHashed) {
  const Campaign c = LoadCampaignString("return { scenario = \"koreasat_opm\", procedure = \"daily_plan.lua\", "
                                        "metrics = { \"result\" }, sweep = { [\"initial.roll_deg\"] = { 0 } } }",
                                        "i.lua");
  const std::map<std::string, std::string> in = CampaignInputs(c);
  const auto has = [&in](const std::string& tail) {
    for (const auto& [path, hash] : in) {
      if (path.size() >= tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("scenarios/koreasat_opm.lua"));
  EXPECT_TRUE(has("scenarios/koreasat_i2.lua"));   // its extends base
  EXPECT_TRUE(has("orbits/koreasat_116e.opm"));   // the orbit file the chain names
  EXPECT_TRUE(has("procedures/daily_plan.lua"));
  EXPECT_TRUE(has("lib/plan.lua"));               // require("plan")
  for (const auto& [path, hash] : in) EXPECT_TRUE(fs::path(path).is_absolute()) << path;
  // A recorded hash that no longer matches names the file.
  Json recorded = Json::object();
  for (const auto& [path, hash] : in) recorded[path] = hash;
  EXPECT_EQ(ChangedInput(recorded), "");
  const std::string some = in.begin()->first;
  recorded[some] = "0000000000000000";
  EXPECT_NE(ChangedInput(recorded).find(some + " changed since the campaign was prepared"), std::string::npos);
  recorded[some] = in.begin()->second;
  recorded["/nonexistent/gone.lua"] = "1";
  EXPECT_NE(ChangedInput(recorded).find("/nonexistent/gone.lua is gone"), std::string::npos);
}

TEST(CampaignDir, RelativeFoldersBecomeAbsolute) {
  EXPECT_EQ(CampaignDir("/a/b/../c/"), "/a/c");
  EXPECT_TRUE(fs::path(CampaignDir("runs/incl")).is_absolute());
  EXPECT_EQ(CampaignDir("runs/incl"), (fs::current_path() / "runs/incl").string());
  EXPECT_THROW((void)CampaignDir(""), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::campaign
