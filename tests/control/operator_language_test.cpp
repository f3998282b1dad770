// The operator command language (control/operator_language.cpp): what each line does, the
// one time grammar it shares with the command line, and bad input refused with a reason
// (never a crash, never a line recorded differently from what was executed).
#include "control/operator_language.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "control/session.hpp"
#include "sim/koreasat_model.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::control {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

sim::Scenario Quiet() {
  sim::Scenario s = testing::KoreasatScenario();
  s.initial.roll_rad = 0.0;
  s.initial.yaw_rad = 0.0;
  s.initial.pitch_rad = 0.0;
  return s;
}

TEST(OperatorLanguage, ParsesAndValidatesLines) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(100.0).ok());
  EXPECT_TRUE(ExecuteOperatorLine(session, "hold pivot", nullptr).ok);
  EXPECT_TRUE(session.held(Axis::kPivot));
  EXPECT_TRUE(ExecuteOperatorLine(session, "release all", nullptr).ok);
  EXPECT_FALSE(session.held(Axis::kPivot));
  OperatorResult r = ExecuteOperatorLine(session, "pivot step -0.1", nullptr);
  EXPECT_TRUE(r.ok) << r.message;
  r = ExecuteOperatorLine(session, "insert +00:30:00 pivot pair rate 0.01", nullptr);
  EXPECT_TRUE(r.ok) << r.message;
  const Command& inserted = session.queue().retained().back();
  EXPECT_EQ(inserted.kind, CommandKind::kPivotPair);
  EXPECT_NEAR(inserted.t_tag, 1900.0, 1e-9);
  EXPECT_EQ(inserted.source, CommandSource::kOperator);
  for (const char* bad : {"hold", "hold yaw", "pivot step", "pivot step abc", "torquer 2", "frobnicate",
                          "cancel x", "insert pivot_pair", "pitch bias"}) {
    const size_t events = session.events().size(), commands = session.queue().retained().size();
    r = ExecuteOperatorLine(session, bad, nullptr);
    EXPECT_FALSE(r.ok) << bad;
    EXPECT_FALSE(r.message.empty());
    EXPECT_EQ(session.queue().retained().size(), commands) << bad << ": changed nothing";
    EXPECT_EQ(session.events().size(), events) << bad;
  }
  EXPECT_EQ(ParseTimeTag("1d02:00:00", 0.0), 93600.0);
  EXPECT_EQ(ParseTimeTag("+90m", 100.0), 5500.0);
  EXPECT_EQ(ParseTimeTag("1.5h", 0.0), 5400.0);
  EXPECT_NE(ConfirmationNeeded(session, "pivot step 1.0", nullptr), "");
  EXPECT_EQ(ConfirmationNeeded(session, "pivot step 0.1", nullptr), "");
  // Lines that reached the session are recorded for replay; bad ones are not.
  EXPECT_EQ(session.operator_inputs().size(), 4u);
}

// A procedure engine stand-in: one open prompt at a time.
class FakeProcedures : public ProcedureControl {
 public:
  std::string open_key;
  std::vector<std::pair<std::string, std::string>> answers;
  std::string ControlProcedure(const std::string& verb) override { return verb; }
  bool procedure_paused() const override { return false; }
  std::string AnswerPrompt(const std::string& key, const std::string& value) override {
    if (key != open_key) throw std::invalid_argument("no prompt '" + key + "' is open");
    answers.emplace_back(key, value);
    open_key.clear();
    return "answered " + key;
  }
};

TEST(OperatorLanguage, AnswerGivesTheValueToTheOpenPromptAndIsRecorded) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(100.0).ok());
  FakeProcedures procs;
  procs.open_key = "target";
  OperatorResult r = ExecuteOperatorLine(session, "answer target  east station # 2 ", &procs);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.message, "answered target");
  ASSERT_EQ(procs.answers.size(), 1u);
  // VALUE: the rest of the line as typed, inner blanks and '#' kept, trimmed at both ends.
  EXPECT_EQ(procs.answers[0].second, "east station # 2");
  ASSERT_EQ(session.operator_inputs().size(), 1u);
  EXPECT_EQ(session.operator_inputs()[0].first, 100.0);
  EXPECT_EQ(session.operator_inputs()[0].second, "answer target  east station # 2 ");

  // No prompt of that key: recorded (it reached the procedures), an error in the log.
  const size_t events = session.events().size();
  r = ExecuteOperatorLine(session, "answer target west", &procs);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no prompt 'target' is open");
  EXPECT_EQ(session.operator_inputs().size(), 2u);
  EXPECT_EQ(session.events().retained().back().kind, EventKind::kError);
  EXPECT_GT(session.events().size(), events);

  // A quoted key with blanks (a step's on_fail = "ask": "step:NAME"); no value: the default.
  procs.open_key = "step:acquire \"yaw\"";
  const std::string line = AnswerLine(procs.open_key, "  retry ");
  EXPECT_EQ(line, "answer \"step:acquire \\\"yaw\\\"\" retry");
  EXPECT_EQ(ParseAnswerLine(line), std::make_pair(procs.open_key, std::string("retry")));
  EXPECT_TRUE(ExecuteOperatorLine(session, line, &procs).ok);
  EXPECT_EQ(procs.answers.back(), std::make_pair(std::string("step:acquire \"yaw\""), std::string("retry")));
  EXPECT_EQ(AnswerLine("go", ""), "answer go");
  EXPECT_EQ(ParseAnswerLine("answer go"), std::make_pair(std::string("go"), std::string()));
  EXPECT_EQ(ParseAnswerLine("hold pivot"), std::nullopt);
  EXPECT_NO_THROW(ValidateOperatorLine("answer go yes"));

  // Bad lines change nothing and are not recorded; without procedures there is nobody to answer.
  const size_t inputs = session.operator_inputs().size();
  for (const char* bad : {"answer", "answer   ", "answer \"open yes", "answer \"\" yes", "answer \"k\"x yes"}) {
    r = ExecuteOperatorLine(session, bad, &procs);
    EXPECT_FALSE(r.ok) << bad;
    EXPECT_THROW(ValidateOperatorLine(bad), std::invalid_argument) << bad;
  }
  r = ExecuteOperatorLine(session, "answer go yes", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no procedure is running");
  EXPECT_EQ(session.operator_inputs().size(), inputs);
  EXPECT_EQ(ConfirmationNeeded(session, "answer go yes", &procs), "");

  // Listed for completion and help.
  const std::vector<std::string> words = OperatorCommandWords();
  EXPECT_NE(std::find(words.begin(), words.end(), "answer"), words.end());
  EXPECT_NE(OperatorLanguageHelp().find("\nanswer KEY"), std::string::npos);
}

// ----- Bad input (issue 9): each of these crashed, overflowed or misreported before.

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// An operator file in a temporary directory, removed at the end of the test.
class OperatorFile {
 public:
  explicit OperatorFile(const std::string& text)
      : path_((std::filesystem::temp_directory_path() /
               ("tiltops_operator_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".txt"))
                  .string()) {
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~OperatorFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

TEST(OperatorFile, ATabAfterTheTimeTagIsABlank) {
  const OperatorFile ok("3600\thold pivot\n3700\t \trelease pivot \t\n");
  const std::vector<TimedOperatorLine> lines = LoadOperatorFile(ok.path());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].line, "hold pivot");
  EXPECT_EQ(lines[1].line, "release pivot");
  EXPECT_EQ(lines[1].t_s, 3700.0);
  // A time tag and nothing but blanks after it: an error with file:line, not substr's out_of_range.
  for (const char* text : {"3600\t\n", "3600 \t\n", "3600\t\r\n"}) {
    const OperatorFile bad(text);
    EXPECT_EQ(ErrorOf([&] { LoadOperatorFile(bad.path()); }),
              "operator " + bad.path() + ":1: expected 'TIME COMMAND'") << text;
  }
}

TEST(OperatorLanguage, CancelIdsBeyondIntAreRefusedNotWrapped) {
  Session session(Quiet());
  for (const char* bad : {"cancel 1e10", "cancel 2147483648", "cancel 99999999999", "cancel 0", "cancel -3",
                          "cancel 1.5", "cancel 1e1", "cancel 0x10"}) {
    const OperatorResult r = ExecuteOperatorLine(session, bad, nullptr);
    EXPECT_FALSE(r.ok) << bad;
    EXPECT_THAT(r.message, HasSubstr("command id must be a whole number from 1 to 2147483647")) << bad;
    EXPECT_THAT(r.message, Not(HasSubstr("#-"))) << bad;
  }
  EXPECT_TRUE(session.operator_inputs().empty());
  const OperatorResult r = ExecuteOperatorLine(session, "cancel 2147483647", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no command #2147483647");
}

TEST(OperatorLanguage, NegativeTimeIsCalledSo) {
  const OperatorFile file("-1d01:00:00 hold pivot\n");
  const std::string e = ErrorOf([&] { LoadOperatorFile(file.path()); });
  EXPECT_THAT(e, HasSubstr(":1: negative time \"-1d01:00:00\""));
  EXPECT_THAT(e, Not(HasSubstr("backwards")));
  Session session(Quiet());
  const OperatorResult r = ExecuteOperatorLine(session, "pivot step 0.1 at -00:10:00", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("negative time"));
  // Going backwards is still its own error, with both times.
  const OperatorFile back("3600 hold pivot\n1800 release pivot\n");
  EXPECT_THAT(ErrorOf([&] { LoadOperatorFile(back.path()); }),
              HasSubstr(":2: time tags must not go backwards (00:30:00 after 01:00:00)"));
}

TEST(OperatorLanguage, OneTimeGrammarWithTheCommandLine) {
  Session session(Quiet());
  ASSERT_TRUE(session.AdvanceTo(100.0).ok());
  OperatorResult r = ExecuteOperatorLine(session, "insert 01:30:00 pivot pair", nullptr);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(session.queue().retained().back().t_tag, 5400.0);
  r = ExecuteOperatorLine(session, "insert 1.5h pitch bias 0.01", nullptr);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(session.queue().retained().back().t_tag, 5400.0);
  // Refused with the very words `tiltops run --duration 1e300d` uses (util::ParseDuration).
  const size_t commands = session.queue().retained().size();
  r = ExecuteOperatorLine(session, "insert +1e300d pivot pair", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, ErrorOf([] { util::ParseDuration("1e300d"); }));
  EXPECT_THAT(r.message, HasSubstr("longer than 3650 days"));
  r = ExecuteOperatorLine(session, "pivot pair at 1e300d", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, HasSubstr("longer than 3650 days"));
  EXPECT_EQ(session.queue().retained().size(), commands);
}

TEST(OperatorLanguage, ControlCharactersAreRefusedSoTheRecordIsTheLine) {
  Session session(Quiet());
  const std::string with_nul("note before\0after", 17);
  OperatorResult r = ExecuteOperatorLine(session, with_nul, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "control character \\x00 at column 12 (operator lines are text)");
  r = ExecuteOperatorLine(session, "note one\ntwo", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(session.operator_inputs().empty());
  // A TAB is a blank, as in a file.
  r = ExecuteOperatorLine(session, "hold\tpivot", nullptr);
  EXPECT_TRUE(r.ok) << r.message;
  // In a file: refused with file:line, so a replay can never differ from what ran.
  const OperatorFile file(std::string("10 hold pivot\n20 note a\0b\n", 27));
  EXPECT_EQ(ErrorOf([&] { LoadOperatorFile(file.path()); }),
            "operator " + file.path() + ":2: control character \\x00 at column 10 (operator lines are text)");
}

TEST(OperatorLanguage, LineLengthAndNestingAreBounded) {
  Session session(Quiet());
  std::string nested;
  for (int i = 0; i < 12000; ++i) nested += "insert +1m ";
  nested += "pivot pair";
  ASSERT_GT(nested.size(), 120000u);
  OperatorResult r = ExecuteOperatorLine(session, nested, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "line is 132010 bytes long; operator lines are at most 4096");
  // Short enough, but an insert inside an insert.
  r = ExecuteOperatorLine(session, "insert +1m insert +2m pivot pair", nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "insert takes one spacecraft command, not another insert");
  EXPECT_TRUE(session.operator_inputs().empty());
  EXPECT_THROW(ValidateOperatorLine("note " + std::string(5000, 'x')), std::invalid_argument);
  EXPECT_NO_THROW(ValidateOperatorLine("note " + std::string(4000, 'x')));
}

// Issue 11: `mark NAME` is an instructor's named point; it is recorded like any input (the
// rewind reads it back from the journal) and changes nothing else.
TEST(OperatorLanguage, AMarkIsARecordedNameAndNothingElse) {
  Session session(Quiet());
  (void)session.AdvanceTo(600.0);
  const size_t commands = session.queue().retained().size();
  const OperatorResult r = ExecuteOperatorLine(session, "mark before-node", nullptr);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.message, "mark before-node at 00:10:00 (rewind before-node comes back here)");
  ASSERT_EQ(session.operator_inputs().size(), 1u);
  EXPECT_EQ(session.operator_inputs()[0], (std::pair<double, std::string>{600.0, "mark before-node"}));
  EXPECT_EQ(session.queue().retained().size(), commands) << "no command";
  for (const std::string& bad : std::vector<std::string>{"mark", "mark a b", "mark 12:00:00", "mark -x", "mark a/b", "mark " + std::string(65, 'a')}) {
    EXPECT_THROW(ValidateOperatorLine(bad), std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW(ValidateOperatorLine("mark node_2.pre-burn"));
  const std::vector<std::string> words = OperatorCommandWords();
  EXPECT_NE(std::find(words.begin(), words.end(), "mark"), words.end());
  EXPECT_NE(OperatorLanguageHelp().find("\nmark NAME"), std::string::npos);
}

// Issue 29: inputs.txt, every station's lines role-tagged in the order entered; its times
// read back to the same doubles; a bad role, a line the role does not take, a time going
// backwards refused with "inputs FILE:LINE:".
TEST(InputsFile, RoleTaggedLinesInTheirOrderWithExactTimes) {
  const OperatorFile ok(std::string(kInputsFileHeader) +
                        "1800 operator hold pivot\n"
                        "1800 instructor fault earth_sensor bias roll 0.1\n"
                        "1800.0000000000002 operator   # not run: pivto  (unknown command)\n"
                        "2400.25\tinstructor\tfault clear 1\n");
  const std::vector<TimedOperatorLine> lines = LoadInputsFile(ok.path());
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_FALSE(lines[0].instructor);
  EXPECT_EQ(lines[0].line, "hold pivot");
  EXPECT_TRUE(lines[1].instructor);
  EXPECT_EQ(lines[1].line, "fault earth_sensor bias roll 0.1");
  EXPECT_EQ(lines[2].t_s, 1800.0000000000002);
  EXPECT_NE(lines[2].t_s, 1800.0);
  EXPECT_EQ(lines[2].line, "# not run: pivto  (unknown command)");
  EXPECT_TRUE(lines[3].instructor);
  EXPECT_EQ(lines[3].t_s, 2400.25);
  EXPECT_EQ(lines[3].line_no, 7);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"100 pilot hold pivot\n", ":1: the role after the time must be operator or instructor, got 'pilot'"},
      {"100 hold pivot\n", ":1: the role after the time must be operator or instructor, got 'hold'"},
      {"100 operator\n", ":1: expected a line after the role operator"},
      {"100 instructor hold pivot\n", ":1: an instructor line is a `fault ...` line"},
      {"100 operator fault pivot stuck\n", ":1: fault is an instructor command"},
      {"100 operator hold pivot\n50 instructor fault pivot stuck\n", ":2: time tags must not go backwards"},
      {"100\n", ":1: expected 'TIME operator|instructor LINE'"},
  };
  for (const auto& [text, why] : bad) {
    const OperatorFile f(text);
    const std::string e = ErrorOf([&] { LoadInputsFile(f.path()); });
    EXPECT_THAT(e, HasSubstr("inputs " + f.path() + why)) << text;
  }
}

}  // namespace
}  // namespace tiltops::control
