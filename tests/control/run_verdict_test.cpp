// The run's verdict: summary.json's "result" and the exit code come from one decision,
// and every reason a run is not a pass keeps it from being one.
#include "control/run_verdict.hpp"

#include <gtest/gtest.h>

#include <csignal>

#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

TEST(RunVerdict, ACleanRunPasses) {
  const RunVerdict v = DecideVerdict({});
  EXPECT_EQ(v.result, "pass");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_TRUE(v.reasons.empty());
}

TEST(RunVerdict, AnAbortedProcedureIsNotAPass) {
  RunFacts f;
  f.procedure_state = "aborted";
  f.procedure_error = "aborted by the operator at t=3600";
  const RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "aborted");
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_EQ(v.reason, "procedure aborted: aborted by the operator at t=3600");
}

TEST(RunVerdict, AnInterruptedRunSaysBySignalAndHowFar) {
  RunFacts f;
  f.signal = SIGTERM;
  f.requested_s = 30 * 86400.0;
  f.simulated_s = 86400.0;
  const RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "interrupted");
  EXPECT_EQ(v.exit_code, 128 + SIGTERM);
  EXPECT_EQ(v.interrupted, "SIGTERM");
  nlohmann::ordered_json j;
  AddVerdict(j, v, f);
  EXPECT_EQ(j["interrupted"], "SIGTERM");
  EXPECT_EQ(j["requested_duration_s"], 2592000.0);
  EXPECT_EQ(j["simulated_duration_s"], 86400.0);
  EXPECT_EQ(j["result"], "interrupted");
  EXPECT_EQ(j["exit_code"], 143);
  EXPECT_EQ(SignalName(SIGHUP), "SIGHUP");
  EXPECT_EQ(SignalName(SIGINT), "SIGINT");
}

TEST(RunVerdict, RejectedOperatorLinesFailTheRunOrEndItWhenStrict) {
  RunFacts f;
  f.operator_rejected = 2;
  f.first_rejection = "operator.txt:8: pivot step 9: rejected: ...";
  f.rejections = {f.first_rejection, "operator.txt:9: cancel 99: no command #99"};
  RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "fail");
  EXPECT_EQ(v.exit_code, 1);
  f.strict_operator = true;
  v = DecideVerdict(f);
  EXPECT_EQ(v.result, "error");
  EXPECT_EQ(v.exit_code, 2);
  nlohmann::ordered_json j;
  AddVerdict(j, v, f);
  EXPECT_EQ(j["operator"]["rejected"], 2);
  EXPECT_EQ(j["operator"]["rejections"][1], "operator.txt:9: cancel 99: no command #99");
}

TEST(RunVerdict, TheMostSeriousReasonDecidesAndEveryReasonIsKept) {
  RunFacts f;
  f.checks_failed = 3;
  f.signal = SIGINT;
  f.write_failure = "telemetry.csv: No space left on device";
  const RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "error");
  EXPECT_EQ(v.exit_code, 2);
  ASSERT_EQ(v.reasons.size(), 3u);
  EXPECT_EQ(v.reasons[0], "write failed: telemetry.csv: No space left on device");
  EXPECT_EQ(v.reasons[2], "3 check(s) failed");
}

// What the recorder reports about its writes, stood in for by a fake.
struct FakeWriter {
  bool broken = false;
  bool failed() const { return broken; }
  std::string failure() const { return "cannot write runs/x/telemetry.csv: No space left on device"; }
};
struct WriterWithoutStatus {};

TEST(RunVerdict, AFailedWriteOfTheRecorderMakesTheRunAnError) {
  FakeWriter w;
  EXPECT_EQ(WriteFailureOf(&w), "");
  w.broken = true;
  RunFacts f;
  f.write_failure = WriteFailureOf(&w);
  const RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "error");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.reason.find("telemetry.csv: No space left on device"), std::string::npos);
  const WriterWithoutStatus none;
  EXPECT_EQ(WriteFailureOf(&none), "");
  EXPECT_EQ(WriteFailureOf(static_cast<const FakeWriter*>(nullptr)), "");
}

TEST(Summary, IsJsonWithTheVerdictAndTheAlarmCounts) {
  Session session(testing::KoreasatScenario());
  ASSERT_TRUE(session.AdvanceTo(600.0).ok());
  RunFacts f;
  f.procedure_state = "aborted";
  const nlohmann::ordered_json procedure = {{"procedure", {{"name", "p"}, {"state", "aborted"}}}};
  const std::string text = session.SummaryJson(1.0, procedure, DecideVerdict(f), f);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["result"], "aborted");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["procedure"]["name"], "p");
  EXPECT_EQ(j["duration_s"], 600.0);
  EXPECT_TRUE(j["alarms"].contains("by_key"));
  EXPECT_EQ(j["alarms_raised"], j["alarms"]["raised"]);
  // The layout of old: one top-level key a line, nested values on the same line.
  EXPECT_NE(text.find("\n  \"procedure\": {\"name\": \"p\", \"state\": \"aborted\"},\n"), std::string::npos);
  EXPECT_NE(text.find("\n  \"duration_s\": 600.0,\n"), std::string::npos);
  // Without a run's facts the checks decide (the console's summary).
  EXPECT_EQ(nlohmann::json::parse(session.SummaryJson(1.0))["result"], "pass");
}

// Issue 28: the operational record beside the checks, and fail_on.
TEST(RunVerdict, TheRecordIsReportedAndFailsOnlyWhereFailOnAsks) {
  RunFacts f;
  f.requested_s = 86400.0;
  f.simulated_s = 86400.0;
  f.record.red_alarms = 2;
  f.record.yellow_alarms = 3;
  f.record.commands_unverified = 4;
  f.record.limits_violated = {"pivot", "pivot_disagree"};
  RunVerdict v = DecideVerdict(f);
  EXPECT_EQ(v.result, "pass");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.line, "PASS with 2 red alarms, 4 commands failed verification, limits violated: pivot, pivot_disagree");
  f.fail_on = ParseFailOn("red", "test");
  v = DecideVerdict(f);
  EXPECT_EQ(v.result, "fail");
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_EQ(v.reasons, std::vector<std::string>{"2 red alarm(s) raised (fail_on red)"});
  EXPECT_EQ(v.line.rfind("FAIL with 2 red alarms", 0), 0u);
  f.fail_on = ParseFailOn(" red , unverified,limits ", "test");
  v = DecideVerdict(f);
  EXPECT_EQ(v.reasons.size(), 3u);
  f.fail_on = ParseFailOn("unverified", "test");
  f.record.commands_unverified = 0;
  EXPECT_EQ(DecideVerdict(f).result, "pass");  // nothing of what it names happened
  EXPECT_EQ(FailOnText(ParseFailOn("limits,red", "x")), "red,limits");
  EXPECT_EQ(FailOnText(ParseFailOn("none", "x")), "none");
  EXPECT_EQ(FailOnText(ParseFailOn("", "x")), "none");
  try {
    ParseFailOn("red,sometimes", "run: --fail-on");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "run: --fail-on: 'sometimes' is not one of red, unverified, limits, none");
  }
  EXPECT_EQ(RecordText({}), "");
  EXPECT_EQ(RecordText({1, 0, 1, {}}), "1 red alarm, 1 command failed verification");
  // A signal still decides first; the record is on its line.
  f.signal = SIGTERM;
  v = DecideVerdict(f);
  EXPECT_EQ(v.result, "interrupted");
  EXPECT_EQ(v.exit_code, 128 + SIGTERM);
  EXPECT_EQ(v.reason, "interrupted by SIGTERM at 1d00:00:00 of the 1d00:00:00 requested");
}

}  // namespace
}  // namespace tiltops::control
