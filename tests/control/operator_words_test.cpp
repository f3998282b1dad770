// control/operator_words: the operator language's word table is what Parse takes: every
// row's example parses, every first word is known to the parser, and the help, the
// completion and `tiltops help commands` are the table's.
#include <gtest/gtest.h>

#include <algorithm>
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
