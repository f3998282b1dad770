// Facts about console/command_line.cpp: completion of command names and keywords, the
// history, line editing, and an error that stays in place until the next edit.
#include "console/command_line.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "console/keys.hpp"
#include "control/operator_language.hpp"

namespace tiltops::console {
namespace {

void Type(CommandLine& l, const std::string& s) {
  for (char c : s) l.HandleKey(static_cast<unsigned char>(c));
}

TEST(CompletionTest, CommandNamesThenKeywords) {
  using V = std::vector<std::string>;
  EXPECT_EQ(CompletionCandidates("ho"), V{"hold"});
  EXPECT_EQ(CompletionCandidates("p"), (V{"pivot", "pitch", "proc"}));
  EXPECT_EQ(CompletionCandidates("hold p"), (V{"pivot", "pitch"}));
  EXPECT_EQ(CompletionCandidates("release "), (V{"pivot", "pitch", "torquer", "all"}));
  EXPECT_EQ(CompletionCandidates("pivot s"), V{"step"});
  EXPECT_EQ(CompletionCandidates("proc "), (V{"pause", "resume", "step", "abort"}));
  EXPECT_EQ(CompletionCandidates("schedule pivot "), (V{"auto", "off"}));
  EXPECT_EQ(CompletionCandidates("insert +00:30:00 piv"), V{"pivot"});
  EXPECT_EQ(CompletionCandidates("insert +00:30:00 pivot p"), V{"pair"});
  EXPECT_TRUE(CompletionCandidates("xyz").empty());
  // Every operator command and every console word completes from its first letters.
  for (const std::string& w : control::OperatorCommandWords()) {
    const auto c = CompletionCandidates(w.substr(0, 2));
    EXPECT_NE(std::find(c.begin(), c.end(), w), c.end()) << w;
  }
  for (const std::string& w : ConsoleCommandWords()) {
    const auto c = CompletionCandidates(w.substr(0, 2));
    EXPECT_NE(std::find(c.begin(), c.end(), w), c.end()) << w;
  }
}

TEST(CommandLineTest, TabCompletesUniquelyOrToTheCommonPrefix) {
  CommandLine l;
  l.Open();
  Type(l, "ho");
  l.HandleKey(key::kTab);
  EXPECT_EQ(l.text(), "hold ");
  Type(l, "p");
  l.HandleKey(key::kTab);  // pivot or pitch: the common "pi", and the choices shown
  EXPECT_EQ(l.text(), "hold pi");
  EXPECT_EQ(l.candidates(), (std::vector<std::string>{"pivot", "pitch"}));
  Type(l, "v");
  EXPECT_TRUE(l.candidates().empty());
  l.HandleKey(key::kTab);
  EXPECT_EQ(l.text(), "hold pivot ");
  EXPECT_NO_THROW(control::ValidateOperatorLine(l.text()));
}

TEST(CommandLineTest, EditingKeys) {
  CommandLine l;
  l.Open();
  Type(l, "pivot step 0.1");
  EXPECT_EQ(l.cursor(), 14);
  l.HandleKey(key::kLeft);
  l.HandleKey(key::kLeft);
  l.HandleKey(key::kBackspace);  // the '0'
  EXPECT_EQ(l.text(), "pivot step .1");
  Type(l, "-0");
  EXPECT_EQ(l.text(), "pivot step -0.1");
  l.HandleKey(key::kHome);
  l.HandleKey(key::kDelete);
  EXPECT_EQ(l.text(), "ivot step -0.1");
  l.HandleKey(key::kEnd);
  l.HandleKey(key::Ctrl('w'));
  EXPECT_EQ(l.text(), "ivot step ");
  l.HandleKey(key::Ctrl('u'));
  EXPECT_EQ(l.text(), "");
  EXPECT_EQ(l.HandleKey(key::kBackspace), CommandLine::Action::kCancel);  // empty: closes
  Type(l, "ack");
  EXPECT_EQ(l.HandleKey(key::kEnter), CommandLine::Action::kSubmit);
  EXPECT_EQ(l.text(), "ack");
  EXPECT_EQ(l.HandleKey(key::kEscape), CommandLine::Action::kCancel);
}

TEST(CommandLineTest, HistoryBrowsesAndRestoresTheLineBeingTyped) {
  CommandLine l;
  l.AddHistory("hold pivot");
  l.AddHistory("pivot step 0.1");
  l.AddHistory("pivot step 0.1");  // no duplicates in a row
  EXPECT_EQ(l.history().size(), 2u);
  l.Open();
  l.HandleKey(key::kUp);  // nothing typed: every line
  EXPECT_EQ(l.text(), "pivot step 0.1");
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "hold pivot");
  l.HandleKey(key::kUp);  // the oldest stays
  EXPECT_EQ(l.text(), "hold pivot");
  l.HandleKey(key::kDown);
  l.HandleKey(key::kDown);
  EXPECT_EQ(l.text(), "");
  l.Close();
  l.Open();
  Type(l, "rel");  // a prefix no line has: the line stays as typed
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "rel");
}

// Issue 28: as vim's : history, Up and Down go only through the lines that begin with what
// was typed, and Down past the newest gives it back.
TEST(CommandLineTest, UpAndDownFilterTheHistoryByTheTypedPrefix) {
  CommandLine l;
  for (const char* h : {"pivot step 0.1", "hold pivot", "pitch bias 0.02", "pivot pair rate auto", "note x", "pivot step -0.2"}) {
    l.AddHistory(h);
  }
  l.Open();
  Type(l, "piv");
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "pivot step -0.2");
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "pivot pair rate auto");  // "note x" and "pitch bias" skipped
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "pivot step 0.1");
  l.HandleKey(key::kUp);  // no older match: stays
  EXPECT_EQ(l.text(), "pivot step 0.1");
  l.HandleKey(key::kDown);
  EXPECT_EQ(l.text(), "pivot pair rate auto");
  l.HandleKey(key::kDown);
  EXPECT_EQ(l.text(), "pivot step -0.2");
  l.HandleKey(key::kDown);
  EXPECT_EQ(l.text(), "piv");  // back to what was typed
  l.Close();
  l.Open();
  Type(l, "pi");
  l.HandleKey(key::kUp);
  l.HandleKey(key::kUp);
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "pitch bias 0.02");  // "pi" takes the pitch line too
}

// Issue 28: Tab knows every command of the station's role.
TEST(CompletionTest, AnInstructorsLineCompletesTheInstructorsCommands) {
  EXPECT_TRUE(CompletionCandidates("fa").empty()) << "an operator has no fault command";
  EXPECT_EQ(CompletionCandidates("fa", true), std::vector<std::string>{"fault"});
  const std::vector<std::string> kinds = CompletionCandidates("fault ", true);
  for (const char* k : {"clear", "list", "pivot_stuck", "telemetry_gap", "earth_sensor_dropout"}) {
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
  }
  EXPECT_EQ(CompletionCandidates("fault pivot_s", true), std::vector<std::string>{"pivot_stuck"});
  EXPECT_EQ(CompletionCandidates("fault pivot_stuck ", true), (std::vector<std::string>{"at", "for"}));
  // Every first word of both languages, and of the console, completes from its first letters.
  for (const std::string& w : control::OperatorCommandWords()) {
    const std::vector<std::string> c = CompletionCandidates(w.substr(0, w.size() - 1), true);
    EXPECT_NE(std::find(c.begin(), c.end(), w), c.end()) << w;
  }
  CommandLine l;
  l.set_instructor(true);
  l.Open();
  Type(l, "fau");
  l.HandleKey(key::kTab);
  EXPECT_EQ(l.text(), "fault ");
}

// Issue 28: Ctrl-R from normal mode opens the line for the search alone: Esc leaves nothing.
TEST(CommandLineTest, AReverseSearchOpenedAloneLeavesNoLineAfterEsc) {
  CommandLine l;
  l.AddHistory("hold pivot");
  l.OpenReverseSearch();
  EXPECT_TRUE(l.open());
  EXPECT_TRUE(l.reverse_search().active());
  EXPECT_EQ(l.HandleKey(key::kEscape), CommandLine::Action::kCancel);
  // From the : line, Esc ends the search and the line stays with what it had.
  l.Close();
  l.Open();
  Type(l, "pi");
  l.StartReverseSearch();
  EXPECT_EQ(l.HandleKey(key::kEscape), CommandLine::Action::kNone);
  EXPECT_TRUE(l.open());
  EXPECT_EQ(l.text(), "pi");
  // Taken, the line stays open with the match.
  l.Close();
  l.OpenReverseSearch();
  Type(l, "hold");
  EXPECT_EQ(l.HandleKey(key::kEnter), CommandLine::Action::kNone);
  EXPECT_EQ(l.text(), "hold pivot");
  EXPECT_EQ(l.HandleKey(key::kEscape), CommandLine::Action::kCancel);
}

TEST(CommandLineTest, ErrorStaysUntilTheNextEdit) {
  CommandLine l;
  l.Open("pivto step 1");
  l.SetError("unknown command 'pivto'");
  l.HandleKey(key::kLeft);  // moving does not clear it
  EXPECT_FALSE(l.error().empty());
  l.HandleKey(key::kBackspace);
  EXPECT_TRUE(l.error().empty());
}

}  // namespace
}  // namespace tiltops::console
