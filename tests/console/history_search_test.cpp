// Facts about Ctrl-R on the command line (console/history_search.cpp through CommandLine):
// readline's reverse incremental search. The newest line containing the typed text (case
// ignored) is shown; Ctrl-R steps to older ones and skips a line equal to the one shown;
// no match says "failing" and keeps the last match; Backspace widens the search again; Enter
// takes the match onto the line without sending it; Esc gives back what was typed before;
// Ctrl-R on an empty pattern repeats the last search.
#include "console/command_line.hpp"

#include <gtest/gtest.h>

#include <string>

#include "console/keys.hpp"

namespace tiltops::console {
namespace {

void Type(CommandLine& l, const std::string& text) {
  for (const char ch : text) l.HandleKey(static_cast<unsigned char>(ch));
}

CommandLine WithHistory() {
  CommandLine l;
  for (const char* h : {"pitch bias 0.01", "hold pivot", "pivot step -0.1", "release pivot", "pitch bias 0.01",
                        "hold pivot"}) {
    l.AddHistory(h);
  }
  return l;
}

TEST(HistorySearch, TypingNarrowsToTheNewestMatchAndCtrlRStepsOlder) {
  CommandLine l = WithHistory();
  l.Open("typed so far");
  EXPECT_EQ(l.HandleKey(key::Ctrl('r')), CommandLine::Action::kNone);
  ASSERT_TRUE(l.reverse_search().active());
  EXPECT_EQ(l.reverse_search().Prompt(), "(reverse-i-search)'': ");
  EXPECT_EQ(l.reverse_search().shown(), "typed so far") << "no pattern yet: the line as it was";
  Type(l, "PIV");
  EXPECT_EQ(l.reverse_search().shown(), "hold pivot") << "case ignored, newest first";
  EXPECT_EQ(l.reverse_search().match_offset(), 5u);
  l.HandleKey(key::Ctrl('r'));
  EXPECT_EQ(l.reverse_search().shown(), "release pivot");
  l.HandleKey(key::Ctrl('r'));
  EXPECT_EQ(l.reverse_search().shown(), "pivot step -0.1");
  l.HandleKey(key::Ctrl('r'));
  EXPECT_EQ(l.reverse_search().shown(), "hold pivot") << "an older line equal to another shown before is a match";
  l.HandleKey(key::Ctrl('r'));
  EXPECT_TRUE(l.reverse_search().failing()) << "nothing older";
  EXPECT_EQ(l.reverse_search().shown(), "hold pivot");
}

TEST(HistorySearch, NoMatchSaysFailingAndBackspaceWidensAgain) {
  CommandLine l = WithHistory();
  l.Open();
  l.HandleKey(key::Ctrl('r'));
  Type(l, "bias");
  EXPECT_EQ(l.reverse_search().shown(), "pitch bias 0.01");
  EXPECT_FALSE(l.reverse_search().failing());
  l.HandleKey(key::Ctrl('r'));  // the older "pitch bias 0.01" is the same line: no new match
  EXPECT_TRUE(l.reverse_search().failing());
  EXPECT_EQ(l.reverse_search().Prompt(), "(failing reverse-i-search)'bias': ");
  EXPECT_EQ(l.reverse_search().shown(), "pitch bias 0.01") << "the last match stays";
  l.HandleKey(key::kBackspace);
  l.HandleKey(key::kBackspace);
  l.HandleKey(key::kBackspace);
  l.HandleKey(key::kBackspace);
  Type(l, "step");
  EXPECT_FALSE(l.reverse_search().failing());
  EXPECT_EQ(l.reverse_search().shown(), "pivot step -0.1");
}

TEST(HistorySearch, EnterTakesTheMatchAndEscGivesBackTheLine) {
  CommandLine l = WithHistory();
  l.Open("half typed");
  l.HandleKey(key::Ctrl('r'));
  Type(l, "release");
  EXPECT_EQ(l.HandleKey(key::kEnter), CommandLine::Action::kNone) << "taken onto the line, not sent";
  EXPECT_FALSE(l.reverse_search().active());
  EXPECT_EQ(l.text(), "release pivot");
  EXPECT_EQ(l.cursor(), 13);
  EXPECT_EQ(l.HandleKey(key::kEnter), CommandLine::Action::kSubmit) << "the next Enter sends it";

  l.Close();
  l.Open("half typed");
  l.HandleKey(key::Ctrl('r'));
  Type(l, "hold");
  l.HandleKey(key::kEscape);
  EXPECT_FALSE(l.reverse_search().active());
  EXPECT_TRUE(l.open()) << "Esc ends the search, not the line";
  EXPECT_EQ(l.text(), "half typed");

  // Ctrl-R on an empty pattern searches the last pattern taken again.
  l.HandleKey(key::Ctrl('r'));
  l.HandleKey(key::Ctrl('r'));
  EXPECT_EQ(l.reverse_search().pattern(), "release");
  EXPECT_EQ(l.reverse_search().shown(), "release pivot");
  l.Close();
  EXPECT_FALSE(l.reverse_search().active()) << "closing the line ends the search";
}

}  // namespace
}  // namespace tiltops::console
