// scripting/procedure_engine: a procedure is a coroutine on the session's clock. It waits
// in simulated time, starts after the first frame, stops in a known state on every kind of
// error while the session runs on, pauses/steps/aborts on the operator's word, prompts
// without blocking, and describes itself for the console and the summary.
#include "scripting/procedure_engine.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace fs = std::filesystem;

std::string WriteProcedure(const std::string& name, const std::string& text) {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-engine-test");
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::unique_ptr<control::Session> NewSession() {
  return std::make_unique<control::Session>(LoadScenarioFile(DefaultScenarioPath()));
}

bool Logged(const control::Session& s, const std::string& text) {
  for (const control::Event& e : s.events().retained()) {
    if (e.text.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ProcedureEngine, WaitsOnTheSessionClock) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("clock.lua", "wait(100)\nlog('at %.1f', now())\nwait_until(250)\n"));
  EXPECT_EQ(e.state(), ProcedureState::kWaiting);
  EXPECT_EQ(e.NextWakeTime(), 100.0);
  EXPECT_EQ(e.View().current_line, 1);
  ASSERT_TRUE(s->AdvanceTo(150.0).ok());
  EXPECT_TRUE(Logged(*s, "at 100.0"));
  EXPECT_EQ(e.NextWakeTime(), 250.0);
  EXPECT_EQ(e.View().current_line, 3);
  EXPECT_THAT(e.View().state_text, HasSubstr("waiting until t=250.0 s"));
  ASSERT_TRUE(s->AdvanceTo(300.0).ok());
  EXPECT_EQ(e.state(), ProcedureState::kFinished);
  EXPECT_FALSE(e.active());
}

TEST(ProcedureEngine, StartedBeforeTheFirstFrameItRunsRightAfterIt) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  e.Start(WriteProcedure("first_frame.lua", "log('pitch est %.4f at %.1f', tlm('pitch_est_deg'), now())\n"));
  EXPECT_EQ(e.state(), ProcedureState::kWaiting);
  ASSERT_TRUE(s->AdvanceTo(0.0).ok());
  EXPECT_EQ(e.state(), ProcedureState::kFinished) << e.error();
  EXPECT_TRUE(Logged(*s, "at 0.0"));
}

TEST(ProcedureEngine, SyntaxErrorThrowsWithFileAndLine) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  const std::string path = WriteProcedure("syntax.lua", "log('x')\nlocal = 3\n");
  try {
    e.Start(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& ex) {
    EXPECT_THAT(ex.what(), StartsWith(path + ":2:"));
  }
  EXPECT_EQ(e.state(), ProcedureState::kFailed);
  EXPECT_THROW(e.Start("/no/such/procedure.lua"), std::invalid_argument);
}

TEST(ProcedureEngine, RuntimeErrorStopsTheProcedureNotTheSession) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  const std::string path = WriteProcedure("boom.lua", "wait(10)\nlocal t = nil\nlog(t.x)\n");
  e.Start(path);
  ASSERT_TRUE(s->AdvanceTo(3600.0).ok());
  EXPECT_EQ(s->time(), 3600.0);  // the simulation ran on
  EXPECT_EQ(e.state(), ProcedureState::kFailed);
  EXPECT_TRUE(e.errored());
  EXPECT_THAT(e.error(), StartsWith(path + ":3: attempt to index a nil value"));
  EXPECT_THAT(e.traceback(), HasSubstr("stack traceback:"));
  EXPECT_THAT(e.View().error, StartsWith(path + ":3:"));
  EXPECT_EQ(e.NextWakeTime(), std::numeric_limits<double>::infinity());
}

TEST(ProcedureEngine, EndlessLoopIsStoppedNotHung) {
  auto s = NewSession();
  EngineOptions o;
  o.instruction_limit = 100'000;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  const std::string path = WriteProcedure("spin.lua", "local n = 0\nwhile true do n = n + 1 end\n");
  e.Start(path);  // returns
  EXPECT_EQ(e.state(), ProcedureState::kFailed);
  EXPECT_THAT(e.error(), HasSubstr("exceeded 100000 Lua instructions without waiting (an endless loop?)"));
  EXPECT_THAT(e.error(), StartsWith(path + ":2:"));
  ASSERT_TRUE(s->AdvanceTo(60.0).ok());
}

TEST(ProcedureEngine, PauseDefersWakeUpsAndStepRunsToTheNextStep) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("pause.lua",
                         "step('a', function() wait(100) end)\nlog('a done at %.0f', now())\n"
                         "step('b', function() wait(100) end)\nlog('b done at %.0f', now())\n"));
  EXPECT_EQ(e.ControlProcedure("pause"), "procedure pause paused");
  EXPECT_TRUE(e.procedure_paused());
  EXPECT_EQ(e.state(), ProcedureState::kPaused);
  EXPECT_THROW(e.ControlProcedure("pause"), std::invalid_argument);
  s->AdvanceTo(500.0);
  EXPECT_FALSE(Logged(*s, "a done"));
  e.ControlProcedure("step");  // runs the due wake-up, then stops at the start of step b
  s->AdvanceTo(600.0);
  EXPECT_TRUE(Logged(*s, "a done at 500"));
  EXPECT_TRUE(e.procedure_paused());
  EXPECT_EQ(e.View().current_step, "b");
  EXPECT_THAT(e.View().state_text, HasSubstr("at step 'b'"));
  e.ControlProcedure("resume");
  s->AdvanceTo(800.0);
  EXPECT_TRUE(Logged(*s, "b done at 700"));
  EXPECT_EQ(e.state(), ProcedureState::kFinished);
  ASSERT_EQ(e.View().steps.size(), 2u);
  EXPECT_EQ(e.View().steps[1].state, StepStatus::State::kPassed);
  EXPECT_THROW(e.ControlProcedure("resume"), std::invalid_argument);
}

TEST(ProcedureEngine, AbortStopsWhereItIs) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  const std::string path = WriteProcedure("abort.lua", "step('long', function()\n  wait(3000)\nend)\n");
  e.Start(path);
  const control::OperatorResult r = control::ExecuteOperatorLine(*s, "proc abort", &e);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(e.state(), ProcedureState::kAborted);
  EXPECT_THAT(e.error(), HasSubstr("aborted by the operator at " + path + ":2"));
  EXPECT_EQ(e.View().steps.at(0).state, StepStatus::State::kFailed);
  const control::OperatorResult again = control::ExecuteOperatorLine(*s, "proc pause", &e);
  EXPECT_FALSE(again.ok);
  ASSERT_TRUE(s->AdvanceTo(4000.0).ok());
}

TEST(ProcedureEngine, NoProcedureToControl) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  EXPECT_THROW(e.ControlProcedure("pause"), std::invalid_argument);
  EXPECT_THROW(e.AnswerPrompt("yes"), std::invalid_argument);
  EXPECT_EQ(control::SummaryText(e.Summary()), "{\n  \"procedure\": null\n}\n");
  EXPECT_EQ(e.View().state, ProcedureState::kNone);
}

TEST(ProcedureEngine, InteractivePromptWaitsForTheAnswerWhileTheClockRuns) {
  auto s = NewSession();
  EngineOptions o;
  o.interactive = true;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("prompt.lua", "local go = confirm('go', 'Go ahead?', false)\nlog('go = %s at %.0f', tostring(go), now())\n"));
  EXPECT_EQ(e.state(), ProcedureState::kPrompting);
  const ProcedureView v = e.View();
  EXPECT_TRUE(v.prompt.active);
  EXPECT_EQ(v.prompt.kind, "confirm");
  EXPECT_EQ(v.prompt.key, "go");
  EXPECT_EQ(v.prompt.default_answer, "no");
  ASSERT_TRUE(s->AdvanceTo(1000.0).ok());
  EXPECT_EQ(e.state(), ProcedureState::kPrompting);
  EXPECT_THROW(e.AnswerPrompt("maybe"), std::invalid_argument);
  e.AnswerPrompt("yes");
  ASSERT_TRUE(s->AdvanceTo(1010.0).ok());
  EXPECT_TRUE(Logged(*s, "go = true at 1000"));
  EXPECT_EQ(e.state(), ProcedureState::kFinished);
}

TEST(ProcedureEngine, InteractivePromptTimeoutTakesTheDefault) {
  auto s = NewSession();
  EngineOptions o;
  o.interactive = true;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("prompt_timeout.lua",
                         "local a = ask('mode', 'Mode?', 'auto', {choices = {'auto', 'manual'}, timeout_s = 60})\n"
                         "log('mode = %s at %.0f', a, now())\n"));
  EXPECT_THROW(e.AnswerPrompt("sideways"), std::invalid_argument);
  ASSERT_TRUE(s->AdvanceTo(100.0).ok());
  EXPECT_TRUE(Logged(*s, "mode = auto at 60"));
}

TEST(ProcedureEngine, HeadlessPromptsNeverBlock) {
  auto s = NewSession();
  EngineOptions o;
  o.answers = {{"mode", "manual"}};
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("prompt_headless.lua", "log('%s %s', ask('mode', 'Mode?', 'auto'), tostring(confirm('go', 'Go?', true)))\n"));
  EXPECT_EQ(e.state(), ProcedureState::kFinished);
  EXPECT_TRUE(Logged(*s, "manual true"));
  EXPECT_TRUE(Logged(*s, "no answer given: took default"));
}

TEST(ProcedureEngine, AScheduledAnswerKeepsThePromptOpenUntilItsOperatorLine) {
  // Headless replay of a console session: the operator file answers `trim` at t = 1200 s.
  auto s = NewSession();
  EngineOptions o;
  o.answers = {{"trim", "0.05"}, {"other", "yes"}};  // the scheduled answer wins over --answer
  o.scheduled_answers = {{1200.0, "trim"}};
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("scheduled_answer.lua",
                         "local a = ask('trim', 'Trim?', '0', {choices = {'0', '0.05', '-0.05'}})\n"
                         "log('trim %s at %.1f', a, now())\n"
                         "cmd.pivot_step{deg = tonumber(a), why = 'trim'}\n"
                         "log('other %s at %.1f', tostring(confirm('other', 'Other?', false)), now())\n"
                         "log('again %s at %.1f', ask('trim', 'Trim again?', '0'), now())\n"
                         "wait(600)\n"));
  EXPECT_EQ(e.state(), ProcedureState::kPrompting);
  const ProcedureView v = e.View();
  EXPECT_TRUE(v.prompt.active);
  EXPECT_EQ(v.prompt.key, "trim");
  EXPECT_EQ(v.prompt.choices, (std::vector<std::string>{"0", "0.05", "-0.05"}));
  ASSERT_TRUE(s->AdvanceTo(1200.0).ok());
  EXPECT_EQ(e.state(), ProcedureState::kPrompting);  // the clock ran on; the prompt waits
  EXPECT_FALSE(Logged(*s, "trim -0.05"));
  // The line runs after AdvanceTo(1200) has returned, as in the console.
  control::OperatorResult r = control::ExecuteOperatorLine(*s, "answer other yes", &e);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no prompt 'other' is open");
  r = control::ExecuteOperatorLine(*s, "answer trim -0.05", &e);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.message, "ask trim: answered -0.05");
  ASSERT_TRUE(s->AdvanceTo(1300.0).ok());
  EXPECT_TRUE(Logged(*s, "trim -0.05 at 1200.0"));
  // What it does after the answer happens at the answer's time.
  const control::Command* step = nullptr;
  for (const control::Command& c : s->queue().retained()) {
    if (c.kind == control::CommandKind::kPivotStep) step = &c;
  }
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->t_created, 1200.0);
  EXPECT_EQ(step->t_tag, 1200.0);
  EXPECT_NEAR(step->value, -0.05 * kDegToRad, 1e-12);
  // Prompts with no scheduled answer (left) behave as before: --answer or the default, at once.
  EXPECT_TRUE(Logged(*s, "other true at 1200.0"));
  EXPECT_TRUE(Logged(*s, "again 0.05 at 1200.0"));  // the scheduled one is used up: --answer
  EXPECT_TRUE(Logged(*s, "ask trim: Trim again? -> 0.05 (given by --answer)"));
  EXPECT_EQ(e.state(), ProcedureState::kWaiting);
}

TEST(ProcedureEngine, AnAnswerForAnotherKeyOrNoPromptIsRefused) {
  auto s = NewSession();
  EngineOptions o;
  o.interactive = true;
  ProcedureEngine e(*s, o);
  s->AdvanceTo(0.0);
  EXPECT_THROW(e.AnswerPrompt("go", "yes"), std::invalid_argument);
  e.Start(WriteProcedure("answer_key.lua", "log('go = %s at %.0f', tostring(confirm('go', 'Go?', false)), now())\n"));
  EXPECT_THROW(e.AnswerPrompt("stop", "yes"), std::invalid_argument);
  EXPECT_THROW(e.AnswerPrompt("go", "maybe"), std::invalid_argument);
  EXPECT_EQ(e.state(), ProcedureState::kPrompting);
  ASSERT_TRUE(s->AdvanceTo(50.0).ok());
  EXPECT_EQ(e.AnswerPrompt("go", ""), "confirm go: answered no");  // empty: the default
  ASSERT_TRUE(s->AdvanceTo(60.0).ok());
  EXPECT_TRUE(Logged(*s, "go = false at 50"));
}

TEST(ProcedureEngine, SummaryJsonDescribesTheProcedure) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  e.Start(WriteProcedure("summary.lua", "step('one', function() check(true, 'fine') end)\nrequire_that(false, 'stop here')\n"));
  // As summary.json lays it out: one line for the member.
  const std::string j = control::SummaryText(e.Summary());
  EXPECT_THAT(j, StartsWith("{\n  \"procedure\": {\"name\": \"summary\""));
  EXPECT_THAT(j, HasSubstr("\"state\": \"failed\", \"stop\": \"check\""));
  EXPECT_THAT(j, HasSubstr("require_that failed: stop here"));
  EXPECT_THAT(j, HasSubstr("{\"name\": \"one\", \"state\": \"passed\""));
  EXPECT_THAT(j, HasSubstr("\"checks\": {\"passed\": 1, \"failed\": 1}"));
  EXPECT_FALSE(e.errored());
  EXPECT_EQ(s->failed_checks(), 1);
}

TEST(ProcedureEngine, ViewHasTheSourceAndTheSteps) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  const std::string path = WriteProcedure("view.lua", "-- a view\nstep('Acquire yaw', function()\n  wait_for(function() return false end, 600, 'yaw settled')\nend)\n");
  e.Start(path);
  const ProcedureView v = e.View();
  EXPECT_EQ(v.name, "view");
  EXPECT_EQ(v.path, path);
  ASSERT_EQ(v.source_lines.size(), 4u);
  EXPECT_EQ(v.source_lines[1], "step('Acquire yaw', function()");
  EXPECT_EQ(v.current_line, 3);
  EXPECT_EQ(v.current_step, "Acquire yaw");
  EXPECT_THAT(v.state_text, HasSubstr("wait_for(yaw settled)"));
  EXPECT_THAT(v.state_text, HasSubstr("10 min left"));
}

TEST(ProcedureEngine, AnotherProcedureAfterTheFirstEnded) {
  auto s = NewSession();
  ProcedureEngine e(*s, {});
  s->AdvanceTo(0.0);
  const std::string a = WriteProcedure("first.lua", "wait(10)\n");
  e.Start(a);
  EXPECT_THROW(e.Start(a), std::invalid_argument);  // still running
  s->AdvanceTo(20.0);
  e.Start(WriteProcedure("second.lua", "log('second')\n"));
  EXPECT_EQ(e.name(), "second");
  EXPECT_EQ(e.state(), ProcedureState::kFinished);
}

TEST(ProcedureEngine, DestroyedBeforeTheSessionUnregistersItself) {
  auto s = NewSession();
  {
    ProcedureEngine e(*s, {});
    s->AdvanceTo(0.0);
    e.Start(WriteProcedure("gone.lua", "wait(100)\nlog('gone procedure still ran')\n"));
    EXPECT_EQ(e.NextWakeTime(), 100.0);
  }
  // The session no longer asks the destroyed engine: nothing wakes at 100 s, the session
  // runs on, and a new engine becomes its host.
  ASSERT_TRUE(s->AdvanceTo(200.0).ok());
  EXPECT_EQ(s->time(), 200.0);
  EXPECT_FALSE(Logged(*s, "gone procedure still ran"));
  ProcedureEngine next(*s, {});
  next.Start(WriteProcedure("next.lua", "wait(10)\nlog('next procedure ran')\n"));
  ASSERT_TRUE(s->AdvanceTo(300.0).ok());
  EXPECT_EQ(next.state(), ProcedureState::kFinished);
  EXPECT_TRUE(Logged(*s, "next procedure ran"));
}

}  // namespace
}  // namespace tiltops::scripting
