// Issue 29: live procedures and procedures that tell the truth (scripting/live_procedures.cpp,
// api_axis.cpp, control/axis_claims.cpp). Two procedures run at once, each in its own
// sandbox and budget; `proc run/list/VERB NAME` go through the one operator language; an
// axis claimed by one is refused to another with the holder named, suspends everyone else's
// automatic commands on it and is given back however the holder ends; a failed check makes
// its step ✗, is never followed by a PASS of the same claim, and a procedure that finished
// with one says "finished, 1 check(s) failed" in its view and its summary.
#include "scripting/procedure_engine.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-live-test");
  fs::create_directories(dir / "lib");
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::unique_ptr<control::Session> NewSession() {
  return std::make_unique<control::Session>(LoadScenarioFile(DefaultScenarioPath()));
}

int Count(const control::Session& s, const std::string& text) {
  int n = 0;
  for (const control::Event& e : s.events().retained()) n += e.text.find(text) != std::string::npos ? 1 : 0;
  return n;
}

EngineOptions Options() {
  EngineOptions o;
  o.lib_dir = (Dir() / "lib").string();
  return o;
}

control::OperatorResult Line(control::Session& s, ProcedureEngine& e, const std::string& line) {
  return control::ExecuteOperatorLine(s, line, &e);
}

TEST(LiveProcedures, TwoAtOnceEachInItsOwnSandboxAndBudget) {
  Write("lib/counter.lua", "return { n = 0 }\n");
  auto s = NewSession();
  EngineOptions o = Options();
  o.instruction_limit = 2'000'000;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(Write("plan_a.lua", "local c = require('counter')\nc.n = c.n + 1\nwait(600)\nlog('A sees %d at %.0f', c.n, now())\n"));
  ASSERT_TRUE(s->AdvanceTo(60.0).ok());
  const control::OperatorResult r = Line(*s, e, "proc run " + Write("live_b.lua", "local c = require('counter')\nlog('B sees %d', c.n)\nwait(60)\nwhile true do end\n"));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(Count(*s, "B sees 0"), 1) << "its own Lua state: the plan's module table is not its";
  ASSERT_TRUE(s->AdvanceTo(700.0).ok());
  const std::vector<ProcedureView> v = e.Views();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "plan_a");
  EXPECT_EQ(v[0].state, ProcedureState::kFinished) << "B's endless loop did not use up A's budget";
  EXPECT_EQ(Count(*s, "A sees 1 at 600"), 1);
  EXPECT_EQ(v[1].name, "live_b");
  EXPECT_EQ(v[1].state, ProcedureState::kFailed);
  EXPECT_THAT(e.live_error(), HasSubstr("live_b: "));
  EXPECT_FALSE(e.errored()) << "the plan's own record is clean";
  // `proc list` names both, with their outcome.
  const control::OperatorResult list = Line(*s, e, "proc list");
  ASSERT_TRUE(list.ok);
  EXPECT_THAT(list.message, HasSubstr("plan_a: finished"));
  EXPECT_THAT(list.message, HasSubstr("live_b: failed"));
  const nlohmann::ordered_json j = e.Summary();
  ASSERT_EQ(j["procedures"].size(), 1u);
  EXPECT_EQ(j["procedures"][0]["name"], "live_b");
}

TEST(LiveProcedures, VerbsGoToTheNamedOrTheFocusedProcedureAndArgsAreParams) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  e.Start(Write("plan_c.lua", "wait(86400)\n"));
  const std::string live = Write("live_d.lua", "log('d wait %s', tostring(param('wait_s', 5)))\nwait(param('wait_s', 5))\n");
  ASSERT_TRUE(Line(*s, e, "proc run " + live + " wait_s=3600").ok);
  EXPECT_EQ(Count(*s, "d wait 3600"), 1);
  EXPECT_FALSE(Line(*s, e, "proc run " + live).ok) << "already waiting: refused";
  EXPECT_THAT(Line(*s, e, "proc run " + live).message, HasSubstr("live_d is already waiting"));
  ASSERT_TRUE(Line(*s, e, "proc pause").ok) << "the focused one: the live one started last";
  EXPECT_EQ(e.Views()[1].state, ProcedureState::kPaused);
  EXPECT_EQ(e.state(), ProcedureState::kWaiting);
  ASSERT_TRUE(Line(*s, e, "proc pause plan_c").ok);
  EXPECT_EQ(e.state(), ProcedureState::kPaused);
  ASSERT_TRUE(Line(*s, e, "proc abort live_d").ok);
  EXPECT_EQ(e.Views()[1].state, ProcedureState::kAborted);
  EXPECT_THAT(Line(*s, e, "proc abort nobody").message, HasSubstr("no procedure 'nobody'"));
  EXPECT_THAT(Line(*s, e, "proc run " + live + " wait_s").message, HasSubstr("must be KEY=VALUE"));
  EXPECT_THAT(Line(*s, e, "proc run no_such_procedure_here").message, HasSubstr("no_such_procedure_here"));
  EXPECT_THAT(Line(*s, e, "proc fly").message, HasSubstr("proc needs run NAME"));
}

TEST(LiveProcedures, AClaimedAxisIsRefusedToAnotherNamingTheHolderAndGivenBackOnAbort) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  e.Start(Write("plan_e.lua", "wait(86400)\n"));
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("holder_a.lua", "assert(axis.claim('pivot'))\nwait(86400)\n")).ok);
  EXPECT_EQ(s->axis_claimant(control::Axis::kPivot), "holder_a");
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("second_b.lua",
      "local ok, why = axis.claim('pivot')\nlog('claim %s: %s; holder %s', tostring(ok), why, axis.holder('pivot'))\n"
      "assert(axis.claim('torquer'))\nwait(86400)\n")).ok);
  EXPECT_EQ(Count(*s, "claim nil: pivot is held by procedure holder_a; holder holder_a"), 1);
  EXPECT_EQ(s->axis_claimant(control::Axis::kTorquer), "second_b") << "another axis is free";
  ASSERT_TRUE(Line(*s, e, "proc abort holder_a").ok);
  EXPECT_EQ(s->axis_claimant(control::Axis::kPivot), "");
  EXPECT_EQ(Count(*s, "pivot given back (holder_a aborted)"), 1);
  // An operator hold is named too.
  ASSERT_TRUE(Line(*s, e, "hold pivot").ok);
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("third_c.lua", "local ok, why = axis.claim('pivot')\nlog('third: %s', why)\n")).ok);
  EXPECT_EQ(Count(*s, "third: pivot is held by the operator"), 1);
}

TEST(LiveProcedures, TheAxisIsGivenBackWhenTheHolderFinishesOrFails) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("done_a.lua", "assert(axis.claim('pivot'))\nwait(100)\n")).ok);
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("fails_b.lua", "assert(axis.claim('torquer'))\nwait(100)\nerror('boom')\n")).ok);
  EXPECT_EQ(s->axis_claimant(control::Axis::kPivot), "done_a");
  EXPECT_EQ(s->axis_claimant(control::Axis::kTorquer), "fails_b");
  ASSERT_TRUE(s->AdvanceTo(300.0).ok());
  EXPECT_EQ(s->axis_claimant(control::Axis::kPivot), "") << "finished";
  EXPECT_EQ(s->axis_claimant(control::Axis::kTorquer), "") << "failed";
  EXPECT_EQ(Count(*s, "pivot given back (done_a finished)"), 1);
  EXPECT_EQ(Count(*s, "torquer given back (fails_b failed)"), 1);
}

TEST(LiveProcedures, TheHoldersAxisSuspendsThePlansCommandsThenTheyResume) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  // The plan's pairs at 600 s and 3000 s; the recovery holds the pivot from 60 s to 1800 s.
  e.Start(Write("plan_f.lua",
                "cmd.pivot_schedule('off')\n"
                "local a = assert(schedule.at(600, 'pivot_pair', {closed_loop = true}))\n"
                "local b = assert(schedule.at(3000, 'pivot_pair', {closed_loop = true}))\n"
                "wait_until(3100)\nlog('pair a %s: %s', a.state, a.reason)\nlog('pair b %s', b.state)\n"));
  ASSERT_TRUE(s->AdvanceTo(60.0).ok());
  ASSERT_TRUE(Line(*s, e, "proc run " + Write("recovery_g.lua",
      "assert(axis.claim('pivot'))\nlocal c = assert(cmd.pivot_pair{rate_deg_s = 1e-4, at = 900})\n"
      "wait_until(1000)\nlog('own pair %s', c.state)\nwait_until(1800)\n")).ok);
  ASSERT_TRUE(s->AdvanceTo(3200.0).ok());
  EXPECT_EQ(Count(*s, "pair a cancelled: suspended: pivot claimed by procedure recovery_g"), 1);
  EXPECT_EQ(Count(*s, "own pair executed"), 1) << "the holder's own commands go";
  EXPECT_EQ(Count(*s, "pair b executed"), 1) << "given back: the plan's pairs resume";
}

TEST(LiveProcedures, TheOperatorLanguageHasProcRunAndProcList) {
  EXPECT_NO_THROW(control::ValidateOperatorLine("proc run pivot_anomaly"));
  EXPECT_NO_THROW(control::ValidateOperatorLine("proc run procedures/pivot_anomaly.lua alarm_wait_s=600 test_deg=0.01"));
  EXPECT_NO_THROW(control::ValidateOperatorLine("proc list"));
  EXPECT_NO_THROW(control::ValidateOperatorLine("proc abort pivot_anomaly"));
  EXPECT_THROW(control::ValidateOperatorLine("proc run"), std::invalid_argument);
  EXPECT_THROW(control::ValidateOperatorLine("proc run x =1"), std::invalid_argument);
  EXPECT_THROW(control::ValidateOperatorLine("proc run x k="), std::invalid_argument);
  EXPECT_THROW(control::ValidateOperatorLine("proc list all"), std::invalid_argument);
  EXPECT_THROW(control::ValidateOperatorLine("proc abort a b"), std::invalid_argument);
  EXPECT_TRUE(control::StartsProcedure("proc run pivot_anomaly"));
  EXPECT_FALSE(control::StartsProcedure("proc list"));
  EXPECT_FALSE(control::StartsProcedure("proc run"));
  auto s = NewSession();
  EXPECT_FALSE(control::ExecuteOperatorLine(*s, "proc run pivot_anomaly", nullptr).ok) << "no host: refused";
}

TEST(ProceduresTellTheTruth, AFailedCheckFailsItsStepAndTheFinishSaysSo) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  e.Start(Write("truth.lua",
                "local ok = step('Test', function() check(false, 'the pivot moves') end)\n"
                "log('step returned %s', tostring(ok))\n"
                "step('Clean', function() check(true, 'telemetry flows') end)\n"));
  ASSERT_EQ(e.state(), ProcedureState::kFinished);
  const ProcedureView v = e.View();
  ASSERT_EQ(v.steps.size(), 2u);
  EXPECT_EQ(v.steps[0].state, StepStatus::State::kFailed) << "✗, not ✓";
  EXPECT_EQ(v.steps[0].message, "1 check(s) failed");
  EXPECT_EQ(v.steps[1].state, StepStatus::State::kPassed);
  EXPECT_EQ(Count(*s, "step returned false"), 1);
  EXPECT_EQ(v.state_text, "finished, 1 check(s) failed");
  EXPECT_EQ(v.outcome, "finished, 1 check(s) failed");
  EXPECT_EQ(e.Summary()["procedure"]["verdict"], "finished, 1 check(s) failed");
  EXPECT_EQ(Count(*s, "PASS the pivot moves"), 0);
  EXPECT_EQ(Count(*s, "FAIL the pivot moves"), 1);
  EXPECT_EQ(Count(*s, "procedure finished, 1 check(s) failed"), 1);
  EXPECT_EQ(s->failed_checks(), 1);
}

TEST(ProceduresTellTheTruth, ACleanFinishIsJustFinished) {
  auto s = NewSession();
  ProcedureEngine e(*s, Options());
  s->AdvanceTo(0.0);
  e.Start(Write("clean.lua", "step('Only', function() check(true, 'fine') end)\n"));
  EXPECT_EQ(e.View().outcome, "finished");
  EXPECT_EQ(e.View().state_text, "finished");
  EXPECT_EQ(e.Summary()["procedure"]["verdict"], "finished");
}

}  // namespace
}  // namespace tiltops::scripting
