// Headless procedure runs (scripting/headless_run), `tiltops check` and `tiltops test`:
// exit codes, the run folder, determinism, and the cost of the Lua layer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "control/operator_language.hpp"
#include "persistence/recorder.hpp"
#include "control/session.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;

namespace fs = std::filesystem;

const std::string kProcedures = std::string(TILTOPS_SOURCE_DIR) + "/procedures/";

fs::path TempDir(const std::string& name) {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-run-test") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunOutcome RunProcedure(const std::string& procedure, double duration_s, const fs::path& out, const std::string& operator_path = {}) {
  RunOptions o;
  o.procedure_path = procedure;
  o.duration_s = duration_s;
  o.out_dir = out.string();
  o.operator_path = operator_path;
  std::ostringstream log;
  return RunHeadless(o, log);
}

TEST(HeadlessRun, ExitCodes) {
  const RunOutcome pass = RunProcedure(kProcedures + "tests/api_time.lua", 3 * 3600.0, TempDir("pass"));
  EXPECT_EQ(pass.exit_code, 0) << pass.message;
  EXPECT_EQ(pass.procedure_state, "finished");
  const RunOutcome fail = RunProcedure(kProcedures + "tests/check_fails.lua", 600.0, TempDir("fail"));
  EXPECT_EQ(fail.exit_code, 1) << fail.message;
  EXPECT_EQ(fail.checks_failed, 1);
  const RunOutcome error = RunProcedure(kProcedures + "tests/runtime_error.lua", 600.0, TempDir("error"));
  EXPECT_EQ(error.exit_code, 2) << error.message;
  EXPECT_THAT(error.procedure_error, HasSubstr("runtime_error.lua:7:"));
  EXPECT_EQ(error.sim_s, 600.0);  // the session ran on after the procedure failed
  const RunOutcome bad = RunProcedure(kProcedures + "no_such_procedure.lua", 600.0, TempDir("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  const RunOutcome aborted = RunProcedure(kProcedures + "tests/watchdog_abort.lua", 600.0, TempDir("aborted"));
  EXPECT_EQ(aborted.exit_code, 1) << aborted.message;
  EXPECT_EQ(aborted.procedure_state, "aborted");
}

TEST(HeadlessRun, TheRunFolderHasTheProcedureAndItsFiles) {
  const fs::path out = TempDir("folder");
  const RunOutcome r = RunProcedure(kProcedures + "tests/api_output.lua", 600.0, out);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(Read(out / "notes.txt"), "first line\nsecond line\n");
  EXPECT_FALSE(fs::exists(out.parent_path() / "escape.txt"));
  const std::string summary = Read(out / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"procedure\": {\"name\": \"api_output\""));
  EXPECT_THAT(summary, HasSubstr("\"state\": \"finished\""));
  const std::string commands = Read(out / "commands.csv");
  const std::string events = Read(out / "events.csv");
  EXPECT_THAT(events, HasSubstr("procedure,api_output"));
  EXPECT_FALSE(commands.empty());
}

TEST(HeadlessRun, SameInputsGiveByteIdenticalTelemetry) {
  const std::string plan = kProcedures + "daily_plan.lua";
  const std::string op = kProcedures + "tests/override_hold.txt";
  const fs::path a = TempDir("determinism_a"), b = TempDir("determinism_b");
  const RunOutcome ra = RunProcedure(plan, 86400.0, a, op);
  const RunOutcome rb = RunProcedure(plan, 86400.0, b, op);
  ASSERT_EQ(ra.exit_code, 0) << ra.message;
  ASSERT_EQ(rb.exit_code, 0) << rb.message;
  const std::string ta = Read(a / "telemetry.csv"), tb = Read(b / "telemetry.csv");
  ASSERT_GT(ta.size(), 1000000u);
  EXPECT_TRUE(ta == tb) << "telemetry.csv differs between two identical runs";
  EXPECT_TRUE(Read(a / "commands.csv") == Read(b / "commands.csv"));
  EXPECT_TRUE(Read(a / "events.csv") == Read(b / "events.csv"));
  EXPECT_THAT(Read(a / "events.csv"), HasSubstr("suspended: pivot held by the operator"));
}

// A procedure that asks at t0 = 0 and trims the pivot with the answer: the console session
// (interactive engine) is answered at t1 = 1234.5 s.
constexpr const char* kAskThenTrim =
    "local a = ask('trim', 'Trim the pivot by (deg)?', '0.05', {choices = {'0.05', '-0.05'}})\n"
    "log('trim %s at %.3f', a, now())\n"
    "local c = cmd.pivot_step{deg = tonumber(a), why = 'operator trim'}\n"
    "c:wait(300)\n"
    "log('after the trim: pivot %+.4f deg', tlm('pivot_deg'))\n"
    "wait(600)\n";

TEST(HeadlessRun, TheOperatorFileAnswersAPromptAtItsTime) {
  const fs::path dir = TempDir("answer");
  std::ofstream(dir / "ask_then_trim.lua") << kAskThenTrim;
  std::ofstream(dir / "operator.txt") << "# a prompt answered after 20 minutes\n1234.5 answer trim -0.05\n";
  RunOptions o;
  o.procedure_path = (dir / "ask_then_trim.lua").string();
  o.duration_s = 3600.0;
  o.operator_path = (dir / "operator.txt").string();
  o.out_dir = (dir / "run").string();
  bool trimmed = false;
  double trim_created = -1.0, trim_tag = -1.0, trim_value = 0.0;
  bool asked_at_0 = false, answered_at_t1 = false;
  o.inspect = [&](const control::Session& s, const ProcedureEngine*) {
    trimmed = false;
    for (const control::Command& c : s.queue().retained()) {
      if (c.kind != control::CommandKind::kPivotStep) continue;
      trimmed = true;
      trim_created = c.t_created;
      trim_tag = c.t_tag;
      trim_value = c.value;
    }
    for (const control::Event& e : s.events().retained()) {
      if (e.t_s == 0.0 && e.text == "ask trim: Trim the pivot by (deg)? (default 0.05)") asked_at_0 = true;
      if (e.t_s == 1234.5 && e.text == "ask trim: answered -0.05 by the operator") answered_at_t1 = true;
    }
  };
  std::ostringstream log;
  const RunOutcome r = RunHeadless(o, log);
  ASSERT_EQ(r.exit_code, 0) << r.message << log.str();
  EXPECT_TRUE(asked_at_0);
  EXPECT_TRUE(answered_at_t1);
  ASSERT_TRUE(trimmed) << "the procedure never trimmed";
  EXPECT_EQ(trim_created, 1234.5);  // the procedure's action after the answer happens at t1
  EXPECT_EQ(trim_tag, 1234.5);
  EXPECT_NEAR(trim_value, -0.05 * 3.14159265358979323846 / 180.0, 1e-12);
  const std::string events = Read(dir / "run" / "events.csv");
  EXPECT_THAT(events, HasSubstr("trim -0.05 at 1234.500"));
  EXPECT_THAT(Read(dir / "run" / "operator.txt"), HasSubstr("1234.5 answer trim -0.05\n"));
  EXPECT_THAT(Read(dir / "run" / "summary.json"), HasSubstr("\"trim: -0.05 (operator)\""));

  // Without the operator file: the default at once (the trim at t0), as before.
  o.operator_path.clear();
  o.out_dir = (dir / "run_default").string();
  const RunOutcome d = RunHeadless(o, log);
  ASSERT_EQ(d.exit_code, 0) << d.message;
  ASSERT_TRUE(trimmed);
  EXPECT_EQ(trim_created, 0.0);
  EXPECT_NEAR(trim_value, 0.05 * 3.14159265358979323846 / 180.0, 1e-12);
}

// A console session (interactive engine, the clock advanced in uneven chunks as frames do,
// the answer typed in the dialog at t1 after AdvanceTo returned) replayed headless from its
// operator.txt: byte-identical telemetry, commands and events.
TEST(HeadlessRun, ReplayOfAConsoleSessionWithAnAnsweredPromptIsByteIdentical) {
  const fs::path dir = TempDir("answer_replay");
  const std::string procedure = (dir / "ask_then_trim.lua").string();
  std::ofstream(procedure) << kAskThenTrim;
  const double t1 = 1234.5, t_end = 3000.0;
  {
    control::Session session(LoadScenarioFile(DefaultScenarioPath()));
    session.AttachRecorder(std::make_unique<persistence::Recorder>((dir / "console").string()));
    EngineOptions eo;
    eo.interactive = true;
    eo.out_dir = (dir / "console").string();
    ProcedureEngine engine(session, eo);
    ASSERT_TRUE(session.AdvanceTo(0.0).ok());
    engine.Start(procedure);
    ASSERT_EQ(engine.state(), ProcedureState::kPrompting);
    double t = 0.0;
    for (int frame = 0; session.time() < t_end; ++frame) {
      t = std::min(t_end, t + 7.3 + (frame % 5));
      if (session.time() < t1 && t > t1) t = t1;  // the operator presses Enter at t1
      ASSERT_TRUE(session.AdvanceTo(t).ok());
      if (session.time() == t1) {
        const control::OperatorResult r =
            control::ExecuteOperatorLine(session, control::AnswerLine(engine.View().prompt.key, "-0.05"), &engine);
        ASSERT_TRUE(r.ok) << r.message;
      }
    }
    session.Finish(0.0, engine.Summary());
  }
  RunOptions o;
  o.procedure_path = procedure;
  o.duration_s = t_end;
  o.operator_path = (dir / "console" / "operator.txt").string();
  o.out_dir = (dir / "replay").string();
  std::ostringstream log;
  const RunOutcome r = RunHeadless(o, log);
  ASSERT_EQ(r.exit_code, 0) << r.message << log.str();
  const std::string tc = Read(dir / "console" / "telemetry.csv"), tr = Read(dir / "replay" / "telemetry.csv");
  ASSERT_GT(tc.size(), 10000u);
  EXPECT_TRUE(tc == tr) << "the replay's telemetry.csv differs from the console session's";
  EXPECT_TRUE(Read(dir / "console" / "commands.csv") == Read(dir / "replay" / "commands.csv"));
  EXPECT_TRUE(Read(dir / "console" / "events.csv") == Read(dir / "replay" / "events.csv"));
  EXPECT_THAT(Read(dir / "replay" / "events.csv"), HasSubstr("trim -0.05 at 1234.500"));
}

// The daily plan's cost against the ground loop alone is a benchmark (tests/benchmarks/).

TEST(ProcedureCheck, FindsBadCommandsWithoutRunning) {
  for (const char* p : {"daily_plan.lua", "yaw_acquisition.lua", "pivot_trim.lua"}) {
    const std::vector<std::string> problems = CheckProcedureFile(kProcedures + p);
    EXPECT_TRUE(problems.empty()) << p << ": " << ::testing::PrintToString(problems);
  }
  const fs::path f = TempDir("check") / "bad.lua";
  std::ofstream(f) << "cmd.pivot_stepp{deg = 0.1}\ncmd.torquer{polarity = 2}\nlocal x = tlm('yaw_est_degs')\n"
                      "schedule.at(now() + 60, 'pivot_pair', {rate = 0.1})\nos.execute('true')\nhold('yaw')\n";
  const std::vector<std::string> problems = CheckProcedureFile(f.string());
  ASSERT_EQ(problems.size(), 6u) << ::testing::PrintToString(problems);
  EXPECT_THAT(problems[0], HasSubstr("bad.lua:1: unknown cmd.pivot_stepp"));
  EXPECT_THAT(problems[1], HasSubstr("bad.lua:2: cmd.torquer would be rejected: torquer polarity 2"));
  EXPECT_THAT(problems[2], HasSubstr("bad.lua:3: tlm: unknown telemetry channel 'yaw_est_degs'"));
  EXPECT_THAT(problems[3], HasSubstr("bad.lua:4: schedule.at pivot_pair: unknown argument 'rate'"));
  EXPECT_THAT(problems[4], HasSubstr("bad.lua:5: 'os' is not available"));
  EXPECT_THAT(problems[5], HasSubstr("bad.lua:6: hold: unknown axis 'yaw'"));
  const fs::path g = TempDir("check2") / "syntax.lua";
  std::ofstream(g) << "wait(1)\nif then\n";
  const std::vector<std::string> syntax = CheckProcedureFile(g.string());
  ASSERT_EQ(syntax.size(), 1u);
  EXPECT_THAT(syntax[0], HasSubstr("syntax.lua:2:"));
}

TEST(ProcedureTests, OneLinePerTestAndAClosingCount) {
  const fs::path dir = TempDir("suite");
  std::ofstream(dir / "good.lua") << "test { duration = '10m' }\ncheck(true, 'fine')\n";
  std::ofstream(dir / "expected_failure.lua") << "test { expect = 'fail' }\ncheck(false, 'on purpose')\n";
  std::ofstream(dir / "wrong.lua") << "test { expect = 'pass' }\nerror('unexpected')\n";
  std::ofstream(dir / "no_header.lua") << "log('not a test')\n";
  const fs::path junit = dir / "junit.xml";
  std::ostringstream out;
  const int rc = RunProcedureTests({dir.string()}, junit.string(), out);
  EXPECT_EQ(rc, 1);
  const std::string text = out.str();
  EXPECT_THAT(text, EndsWith("\n2 passed, 2 failed\n"));
  EXPECT_THAT(text, HasSubstr("PASS expected_failure"));
  EXPECT_THAT(text, HasSubstr("FAIL no_header"));
  EXPECT_THAT(text, HasSubstr("FAIL wrong"));
  const std::string xml = Read(junit);
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"procedures\" tests=\"4\" failures=\"2\""));
  EXPECT_THAT(xml, HasSubstr("<failure message=\"expected pass (exit 0), got exit 2"));
  std::ostringstream none;
  EXPECT_EQ(RunProcedureTests({(dir / "missing").string()}, {}, none), 2);
}

}  // namespace
}  // namespace tiltops::scripting
