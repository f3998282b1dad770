// control/operator_words: the operator language's word table is what Parse takes: every
// row's example parses, every first word is known to the parser, and the help, the
// completion and `tiltops help commands` are the table's.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "control/instructor_language.hpp"
#include "control/language_docs.hpp"
#include "control/operator_language.hpp"
#include "sim/fault_spec.hpp"

namespace tiltops::control {
namespace {

TEST(OperatorWords, EveryExampleParsesAndStartsWithItsWord) {
  ASSERT_GE(OperatorSyntaxTable().size(), 15u);
  for (const OperatorSyntax& s : OperatorSyntaxTable()) {
    EXPECT_NO_THROW(ValidateOperatorLine(s.example)) << s.example;
    const std::string example = s.example, syntax = s.syntax, word = s.word;
    EXPECT_EQ(example.substr(0, example.find(' ')), word) << example;
    EXPECT_EQ(syntax.substr(0, syntax.find(' ')), word) << syntax;
    EXPECT_FALSE(std::string(s.doc).empty()) << syntax;
  }
}

TEST(OperatorWords, EveryWordIsKnownToTheParserAndOthersAreNot) {
  for (const std::string& word : OperatorCommandWords()) {
    try {
      ValidateOperatorLine(word);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).find("unknown command"), std::string::npos) << word << ": " << e.what();
    }
  }
  for (const char* word : {"holdd", "frobnicate", "pivots"}) {
    try {
      ValidateOperatorLine(word);
      ADD_FAILURE() << word << " parsed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown command"), std::string::npos) << e.what();
    }
  }
}

// Parse dispatches on the first word with `v == "WORD"` (operator_language.cpp): every such
// word is a row of the table, so a command cannot be added to the parser undocumented.
TEST(OperatorWords, EveryFirstWordTheParserTakesIsInTheTable) {
  std::ifstream in(std::string(TILTOPS_SOURCE_DIR) + "/control/operator_language.cpp");
  ASSERT_TRUE(in.good());
  const std::string source((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<std::string> words = OperatorCommandWords();
  // The one-word spellings of two-word commands, and the instructor's word (refused here).
  const std::vector<std::string> not_rows = {"pivot_step", "pivot_pair", "pitch_bias", "fault"};
  int found = 0;
  for (std::size_t at = source.find("v == \""); at != std::string::npos; at = source.find("v == \"", at + 1)) {
    const std::size_t start = at + 6;
    const std::string word = source.substr(start, source.find('"', start) - start);
    ++found;
    if (std::find(not_rows.begin(), not_rows.end(), word) != not_rows.end()) continue;
    EXPECT_NE(std::find(words.begin(), words.end(), word), words.end()) << "Parse takes '" << word << "' but the word table has no row";
  }
  EXPECT_GE(found, 15);
}

TEST(OperatorWords, HelpCompletionAndReferenceAreTheTables) {
  const std::vector<std::string> words = OperatorCommandWords();
  const std::string help = OperatorLanguageHelp();
  for (const bool markdown : {false, true}) {
    const std::string page = OperatorLanguageReference(markdown);
    for (const OperatorSyntax& s : OperatorSyntaxTable()) {
      EXPECT_NE(std::find(words.begin(), words.end(), s.word), words.end()) << s.word;
      EXPECT_NE(help.find(s.syntax), std::string::npos) << s.syntax;
      EXPECT_NE(page.find(s.example), std::string::npos) << s.example;
    }
  }
  for (const bool markdown : {false, true}) {
    const std::string page = InstructorLanguageReference(markdown);
    for (const sim::FaultKindInfo& k : sim::FaultKinds()) EXPECT_NE(page.find(k.name), std::string::npos) << k.name;
    for (const InstructorSyntax& s : InstructorSyntaxTable()) EXPECT_NE(page.find(s.syntax), std::string::npos);
  }
}

TEST(OperatorWords, InstructorExamplesAreInstructorLines) {
  for (const InstructorSyntax& s : InstructorSyntaxTable()) EXPECT_TRUE(IsInstructorLine(s.example)) << s.example;
  EXPECT_NO_THROW((void)ParseFaultLine(InstructorSyntaxTable()[0].example, 0.0));
}

}  // namespace
}  // namespace tiltops::control
