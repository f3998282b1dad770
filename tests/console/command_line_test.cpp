// Facts about console/command_line.cpp: completion of command names and keywords, the
// history, line editing, and an error that stays in place until the next edit.
#include "console/command_line.hpp"

#include <gtest/gtest.h>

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
  Type(l, "rel");
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "pivot step 0.1");
  l.HandleKey(key::kUp);
  EXPECT_EQ(l.text(), "hold pivot");
  l.HandleKey(key::kUp);  // the oldest stays
  EXPECT_EQ(l.text(), "hold pivot");
  l.HandleKey(key::kDown);
  l.HandleKey(key::kDown);
  EXPECT_EQ(l.text(), "rel");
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
