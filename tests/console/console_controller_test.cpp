// Facts about the console's consistency (console/console_controller.cpp,
// console_input.cpp), driven without a terminal: what the operator types is checked when
// it is typed, against the state predicted at its execution; a mistyped line closes with
// the error shown and comes back with Up; / searches and never falls through to hotkeys;
// rejected inputs are in the event log as a headless run records them; later rejections
// raise an alarm; Enter shows a row's full record.
#include "console/console_controller.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "console/key_bindings.hpp"
#include "console/keys.hpp"
#include "console_driver.hpp"
#include "console/log_view.hpp"
#include "console/schedule_view.hpp"
#include "control/command.hpp"

namespace tiltops::console {
namespace {

using testing_driver::Contains;
using testing_driver::Options;
using testing_driver::Type;
using testing_driver::Screen;

size_t Errors(const control::Session& s, const std::string& text) {
  size_t n = 0;
  for (const control::Event& e : s.events().retained()) {
    n += e.kind == control::EventKind::kError && e.source == "operator" && Contains(e.text, text) ? 1 : 0;
  }
  return n;
}

TEST(ConsoleConsistency, ProcAbortOnTheLineAsksAsTheXKeyDoes) {
  ConsoleController c(Options(true));
  Type(c, ":proc abort\n");
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kConfirmAbort);
  EXPECT_FALSE(c.line().open());
  c.HandleKey('n');
  EXPECT_TRUE(c.engine()->active()) << "answered no: the procedure runs on";
  EXPECT_TRUE(c.session().operator_inputs().empty()) << "nothing recorded";
  Type(c, ":proc abort\n");
  c.HandleKey('y');
  EXPECT_FALSE(c.engine()->active());
  ASSERT_EQ(c.session().operator_inputs().size(), 1u);
  EXPECT_EQ(c.session().operator_inputs()[0].second, "proc abort");
}

TEST(ConsoleConsistency, ACommandThatWouldBeRejectedIsRejectedWhenTypedWithoutAQuestion) {
  ConsoleController c(Options(false));
  c.AdvanceTo(600.0);
  // Static limits: no "send it?" first.
  Type(c, ":pivot step 99\n");
  EXPECT_EQ(c.dialog(), ConsoleController::DialogKind::kNone);
  EXPECT_TRUE(c.message_error());
  EXPECT_TRUE(Contains(c.message(), "within")) << c.message();
  // The predicted pivot: after a planned +3 deg step, another +3 deg (in 5 min) would
  // reach beyond 4 deg: refused now, not when it is armed.
  Type(c, ":insert +00:01:00 pivot step 3\n");
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kConfirmCommand) << "out of family: asked";
  c.HandleKey('y');
  ASSERT_FALSE(c.message_error()) << c.message();
  Type(c, ":insert +00:05:00 pivot step 3\n");
  EXPECT_EQ(c.dialog(), ConsoleController::DialogKind::kNone) << "no question for a doomed command";
  EXPECT_TRUE(c.message_error());
  EXPECT_TRUE(Contains(c.message(), "would reach")) << c.message();
  EXPECT_TRUE(Contains(c.message(), "00:15:00")) << "times as the screen shows them: " << c.message();
  const control::Command& last = c.session().queue().retained().back();
  EXPECT_EQ(last.state, control::CommandState::kRejected) << "in the history as rejected";
  // As a headless run records a rejected operator line.
  EXPECT_EQ(Errors(c.session(), "pivot step 99"), 1u);
  EXPECT_EQ(Errors(c.session(), "insert +00:05:00 pivot step 3"), 1u);
}

TEST(ConsoleConsistency, ACommandRejectedLaterRaisesAnAlarmOnTheStatusLine) {
  ConsoleController c(Options(false));
  c.AdvanceTo(600.0);
  Type(c, ":hold pivot\n");
  // Accepted when typed (the pivot is near 0), refused when sent: by then an operator step
  // made now has taken the pivot to +2 deg.
  Type(c, ":insert +00:02:00 pivot step 3\n");
  c.HandleKey('y');
  ASSERT_FALSE(c.message_error()) << c.message();
  Type(c, ":pivot step 2\n");
  c.HandleKey('y');
  ASSERT_FALSE(c.message_error()) << c.message();
  const int alarms_before = c.session().unacknowledged_alarms();
  c.AdvanceTo(800.0);
  EXPECT_EQ(c.session().unacknowledged_alarms(), alarms_before + 1);
  EXPECT_TRUE(c.message_error());
  EXPECT_TRUE(Contains(c.message(), "ALARM")) << c.message();
  EXPECT_TRUE(Contains(c.message(), "rejected when sent")) << c.message();
  EXPECT_TRUE(Contains(Screen(c), "ALARMS")) << "the header counts it";
}

TEST(ConsoleConsistency, AMistypedLineClosesWithTheErrorAndUpBringsItBack) {
  ConsoleController c(Options(false));
  Type(c, ":pivto step 1\n");
  EXPECT_FALSE(c.line().open()) << "closed, as vim does";
  EXPECT_TRUE(c.message_error());
  EXPECT_TRUE(Contains(c.message(), "unknown command 'pivto'")) << c.message();
  // Keys typed after it are keys again, never text of the line.
  c.HandleKey(' ');
  EXPECT_EQ(c.ui().mode, RunMode::kPaused);
  c.HandleKey(':');
  c.HandleKey(key::kUp);
  EXPECT_EQ(c.line().text(), "pivto step 1");
  // Issue 28: recorded as the input it was, a comment that runs nothing.
  ASSERT_EQ(c.session().operator_inputs().size(), 1u);
  EXPECT_EQ(c.session().operator_inputs()[0].second.rfind("# not run: pivto step 1  (unknown command 'pivto'", 0), 0u);
  // A console word with a bad argument too.
  c.HandleKey(key::kEscape);
  Type(c, ":warp fast\n");
  EXPECT_FALSE(c.line().open());
  EXPECT_TRUE(Contains(c.message(), "warp needs a number")) << c.message();
}

TEST(ConsoleConsistency, SlashSearchesAndNeverFallsThroughToHotkeys) {
  ConsoleController c(Options(true));
  c.AdvanceTo(3 * 3600.0);
  Screen(c);
  // Today's trap: "/query" quit the console (q, then y).
  Type(c, "/query\n");
  EXPECT_FALSE(c.quit());
  EXPECT_EQ(c.dialog(), ConsoleController::DialogKind::kNone);
  EXPECT_TRUE(Contains(c.message(), "not found")) << c.message();
  EXPECT_FALSE(c.search_active());
  // A search of the log: the newest match first, n older, N newer, highlighted on screen.
  Type(c, "/pivot_pair executed\n");
  ASSERT_TRUE(c.search_active()) << c.message();
  EXPECT_EQ(c.ui().focus, Panel::kLog);
  const long newest = c.ui().highlight_log_seq;
  EXPECT_TRUE(Contains(c.message(), "match 1 of")) << c.message();
  Screen(c);
  c.HandleKey('n');
  const long older = c.ui().highlight_log_seq;
  EXPECT_LT(older, newest);
  EXPECT_TRUE(Contains(c.message(), "match 2 of")) << c.message();
  c.HandleKey('N');
  EXPECT_EQ(c.ui().highlight_log_seq, newest);
  // Enter shows the match's whole event.
  Screen(c);
  c.HandleKey(key::kEnter);
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kRecord);
  EXPECT_TRUE(Contains(c.dialog_model().text, "pivot_pair executed")) << c.dialog_model().text;
  c.HandleKey(key::kEscape);
  c.HandleKey(key::kEscape);
  EXPECT_FALSE(c.search_active());
  EXPECT_EQ(ActionFor('n', c.search_active()), Action::kRunToNext) << "n is the next command again";
}

TEST(ConsoleConsistency, ReleaseWhenNothingIsHeldSaysSo) {
  ConsoleController c(Options(false));
  Type(c, ":release pivot\n");
  EXPECT_TRUE(Contains(c.message(), "pivot is not held: nothing to release")) << c.message();
  Type(c, ":hold pivot\n:release pivot\n");
  EXPECT_TRUE(Contains(c.message(), "released pivot")) << c.message();
}

TEST(ConsoleConsistency, TheFirstScreenNamesTheScenarioAndPausedShowsTheWarp) {
  ConsoleController c(Options(false));
  EXPECT_TRUE(Contains(c.message(), "scenario koreasat_i2")) << c.message();
  c.HandleKey(' ');
  c.HandleKey('+');
  const std::string s = Screen(c);
  EXPECT_TRUE(Contains(s, "koreasat_i2")) << s;
  EXPECT_TRUE(Contains(s, "PAUSED (warp 120x)")) << s;
}

TEST(ConsoleConsistency, ColumnsGrowWithWhatTheyHold) {
  std::vector<HistoryRow> rows(1);
  rows[0].time = FormatClock(70 * 86400.0 + 21 * 3600.0 + 31 * 60.0);
  rows[0].id = 305811;
  rows[0].command = "pivot_pair";
  rows[0].state = "executed";
  Canvas canvas(120, 6);
  DrawHistory(canvas, {0, 0, 120, 6}, rows, 0, true, GlyphsFor(true));
  const std::string text = canvas.Text();
  EXPECT_TRUE(Contains(text, "70d21:31:00 #305811 pivot_pair")) << text;
  EXPECT_EQ(ColumnWidth("in", 10, {"1d02:03:04"}), 10);
  EXPECT_EQ(ColumnWidth("in", 10, {"70d21:31:00"}), 11);
}

TEST(ConsoleConsistency, EnterOnAHistoryRowShowsTheWholeCommand) {
  ConsoleController c(Options(true));
  c.AdvanceTo(2 * 3600.0);
  c.HandleKey('2');
  Screen(c);
  c.HandleKey(key::kEnter);
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kRecord);
  const std::string& t = c.dialog_model().text;
  for (const char* field : {"time tag", "created", "armed", "sent", "executed", "arguments:", "planned", "source:"}) {
    EXPECT_TRUE(Contains(t, field)) << field << " in\n" << t;
  }
}

TEST(ConsoleConsistency, ScreenTimesRewritesSessionSecondsAsTheScreenShowsThem) {
  EXPECT_EQ(ScreenTimes("#12 pivot_step planned for t=5400.0 s"), "#12 pivot_step planned for 01:30:00");
  EXPECT_EQ(ScreenTimes("time tag 90.0 s is in the past (now 100.5 s)"),
            "time tag 00:01:30 is in the past (now 00:01:40)");
  EXPECT_EQ(ScreenTimes("pivot busy until t=90000.0 s (a pulse)"), "pivot busy until 1d01:00:00 (a pulse)");
  EXPECT_EQ(ScreenTimes("rate 0.1 s-1, 3 samples"), "rate 0.1 s-1, 3 samples");
}

// ScreenTimes is a hand scanner (it runs on every log row of every station, every frame);
// the regex it replaced is the reference, on every string built from the pieces that
// matter: each prefix, near misses of it, signs, digits, fractions, " s" and what follows.
std::string ScreenTimesByRegex(const std::string& message) {
  static const std::regex kTime(R"((t=|time tag |now |until |from |at )(-?[0-9]+(\.[0-9]+)?) s\b)");
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), kTime), end; it != end; ++it) {
    const std::smatch& m = *it;
    out.append(last, m[0].first);
    out += (m[1].str() == "t=" ? std::string() : m[1].str()) + util::FormatClock(std::stod(m[2].str()));
    last = m[0].second;
  }
  out.append(last, message.cend());
  return out;
}

TEST(ConsoleConsistency, ScreenTimesIsTheRegexItReplaced) {
  const std::vector<std::string> lead{"", "x ", "that ", "t=", "time tag ", "time tag", "now ", "until ", "from ",
                                      "at ", "at", "T=", "fromat ", "t=t="};
  const std::vector<std::string> number{"", "5", "-5", "--5", "12.5", "12.", ".5", "0", "-0.25", "3600.000", "1e3"};
  const std::vector<std::string> tail{"", " s", " s ", " s.", " s-1", " sec", " s_", "s", "  s", " s, at 60 s", " sx at 7 s"};
  size_t rewritten = 0;
  for (const auto& a : lead) {
    for (const auto& n : number) {
      for (const auto& t : tail) {
        for (const std::string& m : {a + n + t, "(" + a + n + t + ")", a + n + t + a + n + t}) {
          const std::string want = ScreenTimesByRegex(m);
          EXPECT_EQ(ScreenTimes(m), want) << "'" << m << "'";
          rewritten += want != m ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(rewritten, 200u);  // the set exercises the rewrite, not only the misses
}

}  // namespace
}  // namespace tiltops::console
